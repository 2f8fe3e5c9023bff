#include "shell.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>

#include <stddef.h>

#include "../drivers/bootloader.hpp"
#include "../drivers/flags.hpp"
#include "../drivers/reset_cause.hpp"
#include "../drivers/uart.hpp"
#include "control.hpp"
#include "event_log.hpp"
#include "panel.hpp"
#include "psapp/protocol_codes.hpp"
#include "sampler.hpp"
#include "store.hpp"
#include "text.hpp"
#include "units.hpp"
#include "version.hpp"

using namespace pscontrol;

static_assert(PSCONTROL_PROTOCOL[1] - '0' == kProtocolVersion && PSCONTROL_PROTOCOL[2] == 0,
              "version.hpp and protocol_codes.hpp name the same protocol");

namespace {

constexpr uint8_t kInputMax = 64;
// "n:4294967295,w:5000,y:5000,m:5000,e:-5000,mode:1,sat:-1" and CR LF
constexpr uint8_t kDataLineMax = 57;

// A reply too long for one main-loop pass is made a piece a pass (the controller runs in between):
// `get` a parameter a pass, `status` a number a pass, `events` an entry a pass.
enum Job : uint8_t { j_none, j_get, j_status, j_list };

// All the shell's state in one struct. (Reached through a pointer hidden from the optimizer it cost 230 B
// more: LTO inlines the shell into main, whose register pressure then spills the field addresses.)
struct Shell {
    char in[kInputMax + 1];
    uint8_t len;
    uint8_t line_err;  // Err of the line being received (the first fault; a lost byte wins), 0: none
    uint8_t job_n;     // j_get: parameters done; j_status: pieces done; j_list: passes (0: none)
    uint16_t log_every;    // `log every N` (0: off)
    uint16_t log_left;     // steps to the next data line, counted down (0: off: one test for both)
    uint16_t log_dropped;  // data lines not sent
#if PSC_PANEL
    uint8_t save_source;   // kEventFromPanel: the running save is the panel's (answered on the LCD)
#endif
    Sample last;       // the latest control step (status, data lines)
    Sample status;     // the step `status` shows, taken at its first piece
} g_shell;
static_assert(offsetof(Shell, log_left) == offsetof(Shell, log_every) + 2 &&
                  offsetof(Shell, log_dropped) == offsetof(Shell, log_every) + 4,
              "shell_service reaches the three from &log_every");

// The reply in progress is kept in GPIOR2, which nothing else in the application uses: IN/OUT take 2 B
// where LDS/STS take 4 (7 places, 14 B). Every reset clears it: the shell starts with j_none.
Job job() { return Job(GPIOR2); }
void set_job(Job j) { GPIOR2 = j; }

// `version`, and the greeting with " ready" after its NUL (line_P returns where that starts)
const char kIdent[] PROGMEM = "ok " PSCONTROL_IDENT "\0 ready";

// Commands, in Cmd order; "\0"-separated in flash.
enum Cmd : uint8_t { c_get, c_set, c_mode, c_status, c_save, c_load, c_defaults, c_events, c_log, c_version,
                     c_boot, c_none };
const char kCommands[] PROGMEM = "get\0set\0mode\0status\0save\0load\0defaults\0events\0log\0version\0boot";
// Arguments each command takes: least << 4 | most (c_none: any, so that it is answered "unknown
// command" after the same test: no test for c_none first).
const uint8_t kArgs[c_none + 1] PROGMEM = {0x01, 0x22, 0x11, 0, 0, 0, 0, 0, 0x12, 0, 0, 0x0F};

const char kOk[] PROGMEM = "ok";
#if defined(__AVR__)
// (naked: a tail call, which -mcall-prologues never makes; text.cpp)
__attribute__((naked, noinline, noclone)) void ok() {
    asm("ldi r24, lo8(%0)\n\t"
        "ldi r25, hi8(%0)\n\t"
        "rjmp %x1" ::"i"(kOk), "i"(line_P));
}
#else  // the host build of tests/fuzz/fuzz_shell: the same in C++
void ok() { line_P(kOk); }
#endif

// "ok pscontrol <version> p<protocol> <chip>": `version` and the greeting
const char* ident() { return line_P(kIdent); }

#if defined(__AVR__)
__attribute__((naked, noinline, noclone)) void err(Err) {
    asm("rcall %x0\n\t"
        "rjmp %x1" ::"i"(line_err), "i"(line_end));
}
#else
void err(Err e) {
    line_err(uint8_t(e));
    line_end();
}
#endif

// " name=value"
void put_param(ParamId id) {
    line_space();
    line_P(param_name(id));
    line_c('=');
    put_param_value(id);
}

// The words of a line, spaces made NULs: w[0] the command, w[1], w[2] its arguments, w[3] one too many.
// Returns how many (at most 4).
uint8_t split(char* s, char* w[4]) {
    uint8_t n = 0;
    for (;;) {
        while (*s == ' ') *s++ = 0;
        if (!*s || n == 4) return n;
        w[n++] = s;
        while (*s && *s != ' ') ++s;
    }
}

// "ok <what>S seq=N" (what: " saved slot=", " loaded slot=")
void slot_reply(const char* what, uint8_t slot, uint16_t seq) {
    ok();
    line_P(what);
    line_u8(slot);
    line_P(PSTR(" seq="));
    line_u16(seq);
    line_end();
}

void set_param(ParamId id, const char* value) {
    int32_t raw = 0;  // (written by parse_param when it returns ok; LTO cannot see that)
    const ParseResult r = parse_param(id, value, raw);
    if (r != ParseResult::ok) return err(Err(r));
    const Status s = control_set(id, raw);
    if (s != Status::ok) return err(Err(law_error(s)));
    ok();
    put_param(id);
    line_end();
}

// The numbers of `status` and of data lines, by index (status: v_w .. v_n, the drop counters, v_reset).
enum Value : uint8_t { v_w, v_y, v_m, v_sat, v_n, v_reset, v_e, v_mode };
void put_value(const Sample& s, uint8_t i) {
    uint16_t u;  // most are unsigned 16-bit: one conversion at the one line_u16 below
    switch (i) {
        case v_w:
        case v_y:
        case v_m: u = counts_to_mv((&s.w)[i]); break;  // mV of w, y, u
            static_assert(offsetof(Sample, y) == offsetof(Sample, w) + 2 && offsetof(Sample, u) == offsetof(Sample, w) + 4,
                          "w, y, u in a row");
        case v_sat: return line_i(s.sat);
        case v_n: return line_u(s.n);  // the one number beyond 16 bits
        case v_reset: u = uint8_t(reset_kind()); break;
        case v_e: return line_i(int16_t(counts_to_mv(s.w) - counts_to_mv(s.y)));
        default: u = s.automatic;  // v_mode
    }
    line_u16(u);
}

// A data line from the step control_take_sample() gave (docs/protocol.md): n, w, y, m, e in mV, mode,
// saturation as label:value pairs (Arduino Serial Plotter, <= 8). Never delays control: dropped while
// the shell answers or when it does not fit, written whole or not at all (false: dropped).
// Each pair's value index (a byte: v_w is 0), its label and the label's NUL.
const char kDataLine[] PROGMEM = "\x04" "n:\0" "\x00" ",w:\0" "\x01" ",y:\0" "\x02" ",m:\0" "\x06" ",e:\0"
                                 "\x07" ",mode:\0" "\x03" ",sat:";
static_assert(v_n == 4 && v_w == 0 && v_y == 1 && v_m == 2 && v_e == 6 && v_mode == 7 && v_sat == 3,
              "kDataLine's indices");
constexpr uint8_t kDataPairs = 7;
bool data_line(Shell& sh) {
    // a reply being made or waiting (as the last pass left it, a save's too) has the TX buffer
    if (job() || flags::test(flags::kLineReady) || store_busy() || uart_tx_free() < kDataLineMax) return false;
    const char* p = kDataLine;
    for (uint8_t i = kDataPairs; i; --i) {
        const uint8_t v = pgm_read_byte(p);  // the index first: p + 1 is then line_P's result (4 B less)
        p = line_P(p + 1);
        put_value(sh.last, v);
    }
    line_end();
    return true;
}

// status, a number a pass (11 pieces): "ok mode=manual w=5000 y=5000 m=5000 sat=-1 n=4294967295
// drop=65535,65535,65535,65535,65535 reset=16" (at most 101 characters; the algorithm: get algo)
// The loss counters of drop= (rx, tx, log, events, overruns), by address: one interrupt-safe read for
// all five (a case each in put_value cost 20 B more)
const volatile uint16_t* const kDropCounters[] PROGMEM = {&uart_detail::g_rx_dropped, &uart_detail::g_tx_dropped,
                                                          &g_shell.log_dropped, &g_events_lost,
                                                          &sampler_detail::g_s.overruns};
constexpr uint8_t kDrops = sizeof kDropCounters / sizeof kDropCounters[0];
constexpr uint8_t kFirstDrop = v_n + 1;  // drop= follows n=
constexpr uint8_t kStatusPieces = kFirstDrop + kDrops + 1;  // ... and reset= ends the line
static_assert(v_reset == kFirstDrop, "reset= is the piece after the counters");
const char kStatusLabels[] PROGMEM = " w=\0 y=\0 m=\0 sat=\0 n=\0 drop=\0,\0,\0,\0,\0 reset=";
void status_piece(Shell& sh, uint8_t piece) {
    if (piece == 0) {
        sh.status = sh.last;  // one step's values for the whole reply
        ok();
        put_param(ParamId::mode);
    }
    line_P(word_at(kStatusLabels, piece));
    const uint8_t k = uint8_t(piece - kFirstDrop);
    if (k < kDrops) {
#if defined(__AVR__)
        const volatile uint16_t* const c = reinterpret_cast<const volatile uint16_t*>(pgm_read_word(&kDropCounters[k]));
#else
        const volatile uint16_t* const c = kDropCounters[k];  // (the host build: a pointer is wider than a word)
#endif
        cli();
        const uint16_t v = *c;
        sei();
        return line_u16(v);
    }
    put_value(sh.status, piece < kFirstDrop ? piece : uint8_t(piece - kDrops));  // (job_step ends the line)
}

// "ev SEQ SAMPLE KIND ARG", numbers only (psctl events prints the names)
void event_line(const Event& e) {
    line_P(PSTR("ev "));
    line_u16(e.seq);
    line_space();
    line_u(e.sample);
    line_space();
    line_u8(uint8_t(e.kind));
    line_space();
    line_u8(e.arg);
    line_end();
}

// job_n is 0 at the start: it is reset as each job ends (2 places, not the 4 that start one)
void start_job(Shell&, Job j) { set_job(j); }
void end_job(Shell& sh) {
    set_job(j_none);
    sh.job_n = 0;
}

// One piece of the reply in progress.
void job_step(Shell& sh) {
    Event e;
    const uint8_t n = sh.job_n++;  // the piece this pass makes, counted here for every job
    uint8_t pieces;
    switch (job()) {
        case j_get:
            put_param(ParamId(n));
            pieces = kParamCount;
            break;
        case j_status:
            status_piece(sh, n);
            pieces = kStatusPieces;
            break;
        // An entry a pass, then "ok events=N", N the lines this walk listed. (Protocol 2 counted first, in
        // a walk of its own: one line off when the ring writer finished an entry or an event was logged
        // between the two walks; found by pssoak, docs/testing.md.)
        default:  // j_list
            if (uart_tx_free() < 32) {
                sh.job_n = n;  // no line this pass: job_n counts the lines
                return;
            }
            if (events_list_next(e)) return event_line(e);
            ok();
            line_P(PSTR(" events="));
            line_u8(n);
            line_end();
            return end_job(sh);
    }
    if (uint8_t(n + 1) == pieces) {  // the last piece ends the line
        line_end();
        end_job(sh);
    }
}

// `log on` / `log off` / `log every N` (0..10000, 0 = off)
void log_command(Shell& sh, const char* a, const char* b) {
    const uint8_t w = find_word(a, PSTR("off\0on\0every"), 3);  // 0 off, 1 on: N itself; 2 every
    if (w > 2 || (b ? w != 2 : w == 2)) return err(Err::unknown_choice);  // N with `every` only
    uint16_t every = w;
    if (b) {
        const uint32_t n = parse_decimal(b, 0);
        if (not_a_number(n)) return err(Err::bad_number);
        if (n > 10000) return err(Err::out_of_range);
        every = uint16_t(n);
    }
    uint16_t* log = &sh.log_every;  // and log_left after it (LDD/STD, as in shell_service)
#if defined(__AVR__)
    asm("" : "+z"(log));
#endif
    log[0] = log[1] = every;
    ok();
    line_P(PSTR(" log every="));
    line_u16(every);
    line_end();
}

// A save of the set in force started for the shell (source 0) or the panel. With the panel out of line:
// store_save_begin is then called from here alone and inlined (8 B smaller than two calls of it);
// without, inlined into `save` (26 B smaller than out of line).
#if PSC_PANEL
__attribute__((noinline))
#endif
bool save_begin(uint8_t source) {
    if (!store_save_begin(control_params())) return false;
#if PSC_PANEL
    g_shell.save_source = source;
#else
    (void)source;
#endif
    return true;
}

// load or defaults: the whole set replaced, as one event
void replace(bool load) {
    ParamSet p;
    StoreState st;
    if (load) {
        // a save being written would make the newest record the one after it: refused like a save
        if (store_busy()) return err(Err::busy);
        if (!store_load(p, st)) return err(Err::no_record);
    } else {
        default_params(p);
    }
    const Status r = control_replace(p);
    if (r != Status::ok) return err(Err(law_error(r)));
    if (load) {
        const uint8_t slot = uint8_t(st.newest);
        event(EventKind::loaded, slot);
        // (slot 0 or 1: two loads, no index arithmetic)
        return slot_reply(PSTR(" loaded slot="), slot, slot ? st.seq[1] : st.seq[0]);
    }
    event(EventKind::defaults);
    ok();
    line_P(PSTR(" defaults"));
    line_end();
}

void run(Shell& sh, char* s) {
    char* w[4];
    w[1] = w[2] = nullptr;  // the arguments not given (w[0] is read only when n > 0, w[3] never)
    const uint8_t n = split(s, w);
    if (!n) return;  // an empty line gets no reply
    char* const word = w[0];
    char* a = w[1];
    char* const b = w[2];
    const uint8_t cmd = find_word(word, kCommands, c_none);
    {
        // kArgs' nibbles swapped (one instruction; avr-gcc shifts an int 4 times in a loop for >> 4)
        const uint8_t args = pgm_read_byte(&kArgs[cmd]), least = uint8_t(__builtin_avr_swap(args) & 0x0F);
        const uint8_t most = uint8_t(args & 0x0F), given = uint8_t(n - 1);
        if (given < least) return err(Err::missing_argument);
        if (most < given) return err(Err::too_many_arguments);
    }
    ParamId id = ParamId::mode;
    // `get NAME` and `set NAME VALUE`: the name looked up once for both
    if (cmd <= c_set && a && !find_param(a, id)) return err(Err::unknown_parameter);
    switch (cmd) {
        case c_get:
            ok();
            if (!a) return start_job(sh, j_get);  // the parameters follow, one a pass
            put_param(id);
            return line_end();
        case c_set:
            a = b;
            // fall through: the value
        case c_mode: return set_param(id, a);
        case c_status: return start_job(sh, j_status);  // in pieces, from the next pass on
        case c_save:
            // "ok saved ..." follows when the record is written and verified (shell_service)
            if (!save_begin(0)) err(Err::busy);
            return;
        case c_load:
        case c_defaults: return replace(cmd == c_load);
        case c_events:  // listed from the oldest entry, then counted: job_step
            events_list_begin();
            return start_job(sh, j_list);
        case c_log: return log_command(sh, a, b);
        case c_version:
            ident();
            return line_end();
        case c_boot:
            if (!bootloader_present()) return err(Err::no_bootloader);
            ok();
            line_P(PSTR(" boot"));
            line_end();
            bootloader_enter();
        default:
#if PSC_TEST_HOOKS
            if (find_word(word, PSTR("test-hang"), 1) == 0)  // test images only: stop feeding the watchdog
                for (;;) {
                }
#endif
            return err(Err::unknown_command);
    }
}

// Takes received bytes into `in` until a line is whole. Never waits: input is read at once, whatever the
// TX buffer holds, so that a command (and avrdude's sync) always gets through.
__attribute__((noinline)) void receive(Shell& sh) {
    uint8_t len = sh.len, fault = sh.line_err;  // in registers while the bytes come (uart_get is a call)
    char c;
    while (!flags::test(flags::kLineReady) && uart_get(c)) {
        if (c == '\n' || c == '\r') {
            if (!(len | fault)) continue;  // an empty line (also the LF of CR LF) is ignored
            flags::set(flags::kLineReady);  // a whole line waits in `in` for room to answer
            c = 0;  // stored below as the line's NUL (len then counts it: reset with the line)
        } else if (c == kUartLost) {
            fault = uint8_t(Err::input_lost);
            continue;
        } else if (len >= kInputMax) {
            if (!fault) fault = uint8_t(Err::line_too_long);  // the rest of the line is dropped
            continue;
        } else {
            // avrdude's STK500 sync ("0 ") at the start of a line: an upload is starting, reset into the
            // bootloader (its next syncs are answered there)
            if (len == 1 && sh.in[0] == '0' && c == ' ' && bootloader_present()) bootloader_enter();
            if ((uint8_t(c) < 0x20 || uint8_t(c) > 0x7E) && !fault) fault = uint8_t(Err::bad_character);
        }
        sh.in[len++] = c;  // one store for a character and for the NUL
    }
    sh.len = len;
    sh.line_err = fault;
}

}  // namespace

void put_param_value(ParamId id) {
    // the value read after the table's lookup (fewer registers kept across the call); an enumeration's
    // value is always one of its choices here (`set`, the panel, a loaded record, the defaults: all
    // range-checked), so no "?" case as in choice_word()
    if (const uint8_t c = first_choice(id)) line_P(param_word(uint8_t(c + control_params().get(id))));
    else line_fixed(uint32_t(control_params().get(id)), kDecimals);  // every range starts at 0 or above
}

const Sample& shell_sample() { return g_shell.last; }

#if PSC_PANEL
bool shell_save_for_panel() { return save_begin(kEventFromPanel); }
#endif

void shell_init() {
    line_P(ident());  // " ready"
    line_end();  // queued; it goes out once interrupts are on
}

// Inlined into main (its one caller): 22 B smaller with the panel, 6 B without (measured; it was kept
// out when main's register pressure spilled it).
void shell_service() {
    Shell& sh = g_shell;
    // the step control_service() just made (it runs first in the main loop), as a data line if due
    if (control_take_sample(sh.last)) {
        // log_every, log_left, log_dropped through a pointer (LDD/STD: 2 B, LDS/STS: 4; 20 B in all)
        uint16_t* every = &sh.log_every;
#if defined(__AVR__)
        asm("" : "+z"(every));
#endif
        uint16_t& left = every[1];
        if (left && !--left) {
            left = *every;
            if (!data_line(sh)) ++every[2];  // log_dropped
        }
    }
    receive(sh);
    // One answer (or piece of one) a pass, started only when a whole reply fits (replies are never cut);
    // while one waits or is being made (a save's too), data lines are dropped so that the TX buffer
    // drains (<= 33 ms at 38400 baud) and nothing comes between a reply's pieces.
    if (job()) {
        job_step(sh);
    } else if (uart_tx_free() >= kLineMax + 2) {
        // a save is carried on only while its reply would fit, and answered as it ends (the panel's too:
        // it waits no longer than the shell's)
        bool written;
        uint8_t slot;
        uint16_t seq;
        if (store_service(written, slot, seq)) {
#if PSC_PANEL
            const uint8_t panel = sh.save_source;
            sh.save_source = 0;
#else
            constexpr uint8_t panel = 0;
#endif
            uint8_t e = uint8_t(Err::save_failed);
            if (written) {
                event(EventKind::saved, uint8_t(slot | panel));
                e = 0;
            }
#if PSC_PANEL
            if (panel) return panel_saved(e);  // on the LCD, not the UART
#endif
            if (e) return err(Err(e));
            slot_reply(PSTR(" saved slot="), slot, seq);
        } else if (flags::test(flags::kLineReady)) {
            if (sh.line_err) err(Err(sh.line_err));
            else run(sh, sh.in);
            sh.len = sh.line_err = 0;
            flags::clear(flags::kLineReady);
        }
    }
}
