#include "shell.hpp"

#include <avr/pgmspace.h>
#include <string.h>

#include "../drivers/bootloader.hpp"
#include "../drivers/reset_cause.hpp"
#include "../drivers/uart.hpp"
#include "control.hpp"
#include "event_log.hpp"
#include "pscontrol/protocol_codes.hpp"
#include "sampler.hpp"
#include "store.hpp"
#include "text.hpp"
#include "version.hpp"

using namespace pscontrol;

static_assert(PSCONTROL_PROTOCOL[1] - '0' == kProtocolVersion && PSCONTROL_PROTOCOL[2] == 0,
              "version.hpp and protocol_codes.hpp name the same protocol");

namespace {

constexpr uint8_t kInputMax = 64;

char g_in[kInputMax + 1];
uint8_t g_len;
uint8_t g_line_err;  // Err of the line being received (the first fault; a lost byte wins), 0: none
bool g_line_ready;   // a whole line waits in g_in for room to answer
// A reply too long for one main-loop pass at T_v = 1 ms is made a piece a pass (the controller runs in
// between): `get` a parameter a pass (g_line holds the reply meanwhile), `events` an entry a pass.
enum Job : uint8_t { j_none, j_get, j_status, j_count, j_list };
Job g_job;
uint8_t g_job_n;  // j_get: parameters done; j_status: pieces done; j_count: entries counted
uint8_t g_saved;     // a finished save waiting for room to answer: 1 written, 2 failed
uint8_t g_saved_slot;
uint16_t g_saved_seq;
Sample g_last;  // the latest control step (status, data lines)
uint16_t g_log_every, g_log_count, g_log_dropped;  // `log every N` (0: off); data lines not sent

const char kIdent[] PROGMEM = " " PSCONTROL_IDENT;  // `version` and the greeting

// Commands, in Cmd order; "\0"-separated in flash.
enum Cmd : uint8_t { c_get, c_set, c_mode, c_status, c_save, c_load, c_defaults, c_events, c_log, c_version,
                     c_boot, c_none };
const char kCommands[] PROGMEM = "get\0set\0mode\0status\0save\0load\0defaults\0events\0log\0version\0boot\0";
// Arguments each command takes: least << 4 | most.
const uint8_t kArgs[c_none] PROGMEM = {0x01, 0x22, 0x11, 0, 0, 0, 0, 0, 0x12, 0, 0};

uint8_t lookup(const char* word) {
    const char* t = kCommands;
    uint8_t i = 0;
    for (; i < c_none; ++i) {
        if (strcmp_P(word, t) == 0) break;
        t += strlen_P(t) + 1;
    }
    return i;
}

void ok() {
    line_begin();
    line_P(PSTR("ok"));
}

void err(uint8_t code) {
    line_begin();
    line_P(PSTR("err "));
    line_u(code);
    line_send();
}
void err(Err e) { err(uint8_t(e)); }

void put_param(ParamId id) {
    line_c(' ');
    line_P(param_name(id));
    line_c('=');
    char v[16];
    format_param(id, control_params().get(id), v);
    line_s(v);
}

char* next_word(char*& s) {
    while (*s == ' ') ++s;
    if (!*s) return nullptr;
    char* w = s;
    while (*s && *s != ' ') ++s;
    if (*s) *s++ = 0;
    return w;
}

// "ok <what> slot=S seq=N"
void slot_reply(const char* what, uint8_t slot, uint16_t seq) {
    ok();
    line_P(what);
    line_u(slot);
    line_P(PSTR(" seq="));
    line_u(seq);
    line_send();
}

void set_param(const char* name, const char* value) {
    ParamId id;
    if (!find_param(name, id)) return err(Err::unknown_parameter);
    int32_t raw;
    const ParseResult r = parse_param(id, value, raw);
    if (r != ParseResult::ok) return err(uint8_t(r));
    const Status s = control_set(id, raw);
    if (s != Status::ok) return err(law_error(s));
    ok();
    put_param(id);
    line_send();
}

// A data line from the step control_take_sample() gave (docs/protocol.md).
void data_line(const Sample& s) {
    // n, w, y, m, e in mV, mode, saturation: label:value pairs (Arduino Serial Plotter, <= 8)
    const int16_t w_mv = int16_t(counts_to_mv(s.w)), y_mv = int16_t(counts_to_mv(s.y));
    // never delays control: dropped while the shell answers, written whole or not at all
    if (!line_begin_data()) {
        ++g_log_dropped;
        return;
    }
    line_P(PSTR("n:"));
    line_u(s.n);
    line_P(PSTR(",w:"));
    line_u(uint16_t(w_mv));
    line_P(PSTR(",y:"));
    line_u(uint16_t(y_mv));
    line_P(PSTR(",m:"));
    line_u(counts_to_mv(s.u));
    line_P(PSTR(",e:"));
    line_i(w_mv - y_mv);
    line_P(PSTR(",mode:"));
    line_c(s.automatic ? '1' : '0');
    line_P(PSTR(",sat:"));
    line_i(s.sat);
    if (!line_send()) ++g_log_dropped;
}

// status, a number a pass (11 pieces): "ok mode=manual w=5000 y=5000 m=5000 sat=-1 n=4294967295
// drop=65535,65535,65535,65535,65535 reset=16" (at most 101 characters; the algorithm: get algo)
constexpr uint8_t kStatusPieces = 11;
const char kStatusLabels[] PROGMEM = " w=\0 y=\0 m=\0 sat=\0 n=\0 drop=\0,\0,\0,\0,\0 reset=";
Sample g_status;  // one step's values for the whole reply
void status_piece(uint8_t piece) {
    const Sample& s = g_status;
    if (piece == 0) {
        g_status = g_last;
        ok();
        put_param(ParamId::mode);
    }
    const char* label = kStatusLabels;
    for (uint8_t i = piece; i; --i) label += strlen_P(label) + 1;
    line_P(label);
    int32_t v;
    switch (piece) {
        case 0: v = counts_to_mv(s.w); break;
        case 1: v = counts_to_mv(s.y); break;
        case 2: v = counts_to_mv(s.u); break;
        case 3: v = s.sat; break;
        case 4: return line_u(s.n);
        case 5: v = uart_rx_dropped(); break;
        case 6: v = uart_tx_dropped(); break;
        case 7: v = g_log_dropped; break;
        case 8: v = events_lost(); break;
        case 9: v = sampler_overruns(); break;
        default: v = uint8_t(reset_kind());
    }
    line_i(v);
    if (piece == kStatusPieces - 1) line_send();
}

// One piece of the reply in progress.
void job_step() {
    Event e;
    switch (g_job) {
        case j_get:
            put_param(ParamId(g_job_n));
            if (++g_job_n == kParamCount) {
                line_send();
                g_job = j_none;
            }
            return;
        case j_status:
            status_piece(g_job_n);
            if (++g_job_n == kStatusPieces) g_job = j_none;
            return;
        case j_count:  // "ok events=N" (events_count() would read the whole ring in one pass)
            if (events_list_next(e)) {
                ++g_job_n;
                return;
            }
            ok();
            line_P(PSTR(" events="));
            line_u(g_job_n);
            line_send();
            events_list_begin();
            g_job = j_list;
            return;
        case j_list:  // "ev SEQ SAMPLE KIND ARG", numbers only (psctl events prints the names)
            if (uart_tx_free() < 32) return;
            if (!events_list_next(e)) {
                g_job = j_none;
                return;
            }
            line_begin();
            line_P(PSTR("ev "));
            line_u(e.seq);
            line_c(' ');
            line_u(e.sample);
            line_c(' ');
            line_u(uint8_t(e.kind));
            line_c(' ');
            line_u(e.arg);
            line_send();
            return;
        default: return;
    }
}

// N of `log every N`: digits, 0..10000
uint8_t parse_count(const char* s, uint16_t& n) {
    uint16_t v = 0;
    if (!*s) return uint8_t(Err::bad_number);
    for (; *s; ++s) {
        if (*s < '0' || *s > '9') return uint8_t(Err::bad_number);
        if (v > 1000) return uint8_t(Err::out_of_range);
        v = uint16_t(v * 10 + uint8_t(*s - '0'));
    }
    n = v;
    return v > 10000 ? uint8_t(Err::out_of_range) : 0;
}

void run(char* s) {
    char* word = next_word(s);
    if (!word) return;  // an empty line gets no reply
    char* a = next_word(s);
    char* b = next_word(s);
    const uint8_t cmd = lookup(word);
    if (cmd != c_none) {
        const uint8_t args = pgm_read_byte(&kArgs[cmd]);
        const uint8_t given = next_word(s) ? 3 : b ? 2 : a ? 1 : 0;
        if (given < args >> 4) return err(Err::missing_argument);
        if (given > (args & 0x0F)) return err(Err::too_many_arguments);
    }
    switch (cmd) {
        case c_get:
            if (a) {
                ParamId id;
                if (!find_param(a, id)) return err(Err::unknown_parameter);
                ok();
                put_param(id);
                line_send();
            } else {
                ok();
                g_job = j_get;  // the parameters follow, one a pass
                g_job_n = 0;
            }
            return;
        case c_set: return set_param(a, b);
        case c_mode: return set_param("mode", a);
        case c_status:
            g_job = j_status;  // in pieces, the first in this pass
            g_job_n = 0;
            return job_step();
        case c_save:
            // "ok saved ..." follows when the record is written and verified (shell_service)
            if (!store_save_begin(control_params())) err(Err::busy);
            return;
        case c_load: {
            // a save being written would make the newest record the one after it: refused like a save
            if (store_busy()) return err(Err::busy);
            ParamSet p;
            StoreState st;
            if (!store_load(p, st)) return err(Err::no_record);
            const Status r = control_replace(p);
            if (r != Status::ok) return err(law_error(r));
            event(EventKind::loaded, uint8_t(st.newest));
            return slot_reply(PSTR(" loaded slot="), uint8_t(st.newest), st.seq[st.newest]);
        }
        case c_defaults: {
            ParamSet p;
            default_params(p);
            const Status r = control_replace(p);
            if (r != Status::ok) return err(law_error(r));
            event(EventKind::defaults);
            ok();
            line_P(PSTR(" defaults"));
            line_send();
            return;
        }
        case c_events:
            events_list_begin();  // counted first, then listed: job_step
            g_job = j_count;
            g_job_n = 0;
            return;
        case c_log: {
            uint16_t every;
            if (!strcmp_P(a, PSTR("on")) && !b) {
                every = 1;
            } else if (!strcmp_P(a, PSTR("off")) && !b) {
                every = 0;
            } else if (!strcmp_P(a, PSTR("every")) && b) {
                if (const uint8_t e = parse_count(b, every)) return err(e);
            } else {
                return err(Err::unknown_choice);
            }
            g_log_every = every;
            g_log_count = 0;
            ok();
            line_P(PSTR(" log every="));
            line_u(every);
            line_send();
            return;
        }
        case c_version:
            ok();
            line_P(kIdent);
            line_send();
            return;
        case c_boot:
            if (!bootloader_present()) return err(Err::no_bootloader);
            ok();
            line_P(PSTR(" boot"));
            line_send();
            bootloader_enter();
        default:
#if PSC_TEST_HOOKS
            if (!strcmp_P(word, PSTR("test-hang")))  // test images only: stop feeding the watchdog
                for (;;) {
                }
#endif
            return err(Err::unknown_command);
    }
}

// Takes received bytes into g_in until a line is whole. Never waits: input is read at once, whatever the
// TX buffer holds, so that a command (and avrdude's sync) always gets through.
void receive() {
    char c;
    while (!g_line_ready && uart_get(c)) {
        if (c == '\n' || c == '\r') {
            if (g_len || g_line_err) {  // an empty line (also the LF of CR LF) is ignored
                g_in[g_len] = 0;
                g_line_ready = true;
            }
        } else if (c == kUartLost) {
            g_line_err = uint8_t(Err::input_lost);
        } else if (g_len >= kInputMax) {
            if (!g_line_err) g_line_err = uint8_t(Err::line_too_long);  // the rest of the line is dropped
        } else {
            // avrdude's STK500 sync ("0 ") at the start of a line: an upload is starting, reset into the
            // bootloader (its next syncs are answered there)
            if (g_len == 1 && g_in[0] == '0' && c == ' ' && bootloader_present()) bootloader_enter();
            if ((uint8_t(c) < 0x20 || uint8_t(c) > 0x7E) && !g_line_err) g_line_err = uint8_t(Err::bad_character);
            g_in[g_len++] = c;
        }
    }
}

}  // namespace

void shell_init() {
    ok();
    line_P(kIdent);
    line_P(PSTR(" ready"));
    line_send();  // queued; it goes out once interrupts are on
}

void shell_service() {
    // the step control_service() just made (it runs first in the main loop), as a data line if due
    if (control_take_sample(g_last) && g_log_every && ++g_log_count >= g_log_every) {
        g_log_count = 0;
        data_line(g_last);
    }
    bool written;
    uint8_t slot;
    uint16_t seq;
    if (!g_saved && store_service(written, slot, seq)) {
        if (written) event(EventKind::saved, slot);
        g_saved = written ? 1 : 2;
        g_saved_slot = slot;
        g_saved_seq = seq;
    }
    receive();
    // One answer (or piece of one) a pass, started only when a whole reply fits (replies are never cut);
    // while one waits or is being made, data lines are held off so that the TX buffer drains (<= 33 ms at
    // 38400 baud) and g_line stays the reply's.
    if (g_job) {
        job_step();
    } else if (uart_tx_free() >= kLineMax + 2) {
        if (g_saved) {
            if (g_saved == 1) slot_reply(PSTR(" saved slot="), g_saved_slot, g_saved_seq);
            else err(Err::save_failed);
            g_saved = 0;
        } else if (g_line_ready) {
            if (g_line_err) err(g_line_err);
            else run(g_in);
            g_len = g_line_err = 0;
            g_line_ready = false;
        }
    }
    line_hold_data(g_saved || g_job || g_line_ready);
}
