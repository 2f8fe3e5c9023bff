#include "panel.hpp"

#include <avr/io.h>
#include <avr/pgmspace.h>

#include "../drivers/buttons.hpp"
#include "../drivers/lcd.hpp"
#include "control.hpp"
#include "event_log.hpp"
#include "psapp/protocol_codes.hpp"
#include "sampler.hpp"
#include "shell.hpp"
#include "text.hpp"
#include "units.hpp"

using namespace pscontrol;

namespace {
constexpr uint8_t kNoteRefreshes = 4;  // an "err N" or "saved" stays 4 refreshes (0.77..1 s)

// The screens in MENU order, by their parameters: the dashboard (m: moved in manual), the parameter
// screens, save (none: m as a filler).
const ParamId kScreenParam[] PROGMEM = {ParamId::m,  ParamId::w,    ParamId::kr,   ParamId::ti,
                                        ParamId::td, ParamId::tv,   ParamId::eps,  ParamId::algo,
                                        ParamId::mode, ParamId::m,  ParamId::m};
constexpr uint8_t kDashboard = 0, kSave = sizeof kScreenParam - 1, kScreens = kSave + 1;

// The power-on sequence (HD44780 datasheet, figure 24) after kPowerOnSteps, a nibble a step: 3 (then
// >= 4.1 ms: 6 steps), then from kBootRest 3 (>= 100 us), 3, 2: 4-bit; then function set 0x28 (2 lines),
// display on 0x0C (no cursor), entry mode 0x06. No clear: every character is written anyway. (The first
// 3 by itself, not wait entries in the table: 2 B smaller.)
constexpr uint8_t kPowerOnSteps = 50;  // > 40 ms after the supply (15 ms at 4.5 V)
const uint8_t kBoot[] PROGMEM = {3, 3, 2, 2, 8, 0, 0xC, 0, 6};
constexpr uint8_t kBootRest = kPowerOnSteps + 6, kBootSteps = kBootRest + sizeof kBoot;

const char kModeWords[] PROGMEM = "MAN \0AUTO ";

struct Panel {
    // What the LCD is sent, in order, once after each print (a byte a step): set DDRAM address 0, line
    // 1, address 0x40, line 2 (a command has bit 7 set, a character never). No copy of what the LCD
    // shows: a character written again over itself does not flicker.
    char lcd[34];
    uint8_t phase;      // the sampler's phase (ms since the last sampling instant, low byte) at this step
    uint8_t tick;       // steps, wrapping: a reading of the buttons every 8, a refresh every 256
    uint8_t boot;       // steps of the power-on sequence so far
    uint8_t sent;       // bytes of lcd[] sent: 0 (all again) after each print; 34: done. (0 at reset too:
                        // the dashboard is printed in the first steps, long before the power-on sequence ends)
    uint8_t shown;      // the screen
    ParamId id;         // its parameter (the dashboard's: m, moved in manual)
    uint8_t field;      // the next field to print, in half lines (0..3; 4: done)
    uint8_t note;       // the note: an err code, 0: "saved"
    uint8_t note_left;  // refreshes it still stays on line 2 (0: none)
} g_p;

// The panel's state by displacement from one pointer the compiler cannot see through (LDD/STD, 2 B),
// not by 4-byte LDS/STS at each use
Panel& panel() {
    Panel* p = &g_p;
    asm("" : "+r"(p));
    return *p;
}

// the mode in force: 1 automatic, 0 manual (the set's byte as it is: range-checked 0..1, no compare)
uint8_t automatic() { return uint8_t(control_params().get(ParamId::mode)); }

// "err N" (or "saved": 0) on line 2 in place of the value, for a while
void show_note(Panel& p, uint8_t err) {
    p.note = err;
    p.note_left = kNoteRefreshes;  // (printed from field 0 on: act's caller, panel_saved)
}

const int16_t kSteps[] PROGMEM = {1, 10, 100, 1000};

// A button on a screen. A parameter or the mode is changed through control_set() like the shell's `set`,
// logged with the panel as the source; a value beyond the parameter's range is refused as the shell's
// parser refuses it (err 2).
__attribute__((noinline)) void act(Panel& p, uint8_t b) {  // (measured: 6 B smaller than inlined)
    const uint8_t s = p.shown;
    if (b & kMenu) {
        uint8_t next = uint8_t(s + 1);
        if (next == kScreens) next = kDashboard;
        p.shown = next;
        p.id = ParamId(pgm_read_byte(&kScreenParam[next]));
        p.note_left = 0;
        return;  // (with another button: that one is for the screen it was pressed on: ignored)
    }
    if (s == kSave) {
        if ((b & kOk) && !shell_save_for_panel()) show_note(p, uint8_t(Err::busy));  // "saved": panel_saved()
        return;
    }
    ParamId id = p.id;
    int32_t v;
    if (s == kDashboard && (b & kOk)) {  // manual/auto, bumpless as the shell's `mode`
        id = ParamId::mode;
        v = uint8_t(automatic() ^ 1);
    } else {
        // S2/S3 (on the dashboard: m in manual only): the previous/next choice, or one raw unit (0.001),
        // x10 every 8 repeats held, up to 1.000
        if (!(b & (kMinus | kPlus)) || (s == kDashboard && automatic())) return;
        const uint8_t k = param_is_enum(id) ? 0 : uint8_t(buttons_repeats() >> 3);  // (0..3)
        int16_t d = int16_t(pgm_read_word(&kSteps[k]));
        if (!(b & kPlus)) d = int16_t(-d);
        v = control_params().get(id) + d;
    }
    uint8_t e = uint8_t(Err::out_of_range);
    if (param_in_range(id, v)) {
        g_event_source = kEventFromPanel;
        const Status st = control_set(id, v);
        g_event_source = 0;
        if (st == Status::ok) return;
        e = law_error(st);
    }
    show_note(p, e);
}

// Field h (a half line) of the screen: the dashboard has four of 8 characters (w, y, m, the mode), the
// others two lines (h 0 and 2). A note shows in field 2. Blanks, then the text over them: the LCD is
// sent the field only after it is whole.
const uint8_t kFieldAt[] PROGMEM = {1, 9, 18, 26};  // in lcd[]: after the commands at 0 and 17
void print_field(Panel& p, uint8_t h) {
    const uint8_t s = p.shown;
    char* const start = p.lcd + pgm_read_byte(&kFieldAt[h]);
    char* q = start;
    // the field's width in half lines: the dashboard's 1, the others' 2 (LDI, CPSE, LDI: the compiler's
    // branches take 4 B more)
    static_assert(kDashboard == 0, "the dashboard is screen 0");
    uint8_t halves;
    asm("ldi %0, 1\n\t"
        "cpse %1, __zero_reg__\n\t"
        "ldi %0, 2"
        : "=&d"(halves)
        : "r"(s));
    p.field = uint8_t(h + halves);  // the next one
    uint8_t n = uint8_t(halves << 3);
    do *q++ = ' ';
    while (--n);
    g_text_to = start;
    if (h == 2 && p.note_left) {
        if (p.note) line_err(p.note);
        else line_P(PSTR("saved"));
    } else if (s == kDashboard) {
        const Sample& smp = shell_sample();
        if (h < 3) {
            line_c(char(pgm_read_byte(PSTR("wym") + h)));
            line_fixed(counts_to_mv(uint16_t((&smp.w)[h])), 3);  // w, y, u in a row (shell.cpp)
            line_c('V');
        } else {
            line_P(word_at(kModeWords, automatic()));  // the mode in force (the step's lags up to T_v)
            line_c(char(pgm_read_byte(PSTR("v ^") + uint8_t(smp.sat + 1))));  // the saturation -1..1
        }
    } else if (!h) {
        line_P(s == kSave ? PSTR("save?") : param_name(p.id));
    } else if (s == kSave) {
        line_P(PSTR("S4=yes"));
    } else {
        put_param_value(p.id);
    }
    line_to_uart();
    p.sent = 0;
}

// A nibble of the power-on sequence, then a byte of the screen while it has changed
void lcd_step(Panel& p) {
    const uint8_t s = p.boot;
    if (s < kBootSteps) {
        p.boot = uint8_t(s + 1);
        if (s == kPowerOnSteps) lcd_nibble(3);
        else if (s >= kBootRest) lcd_nibble(pgm_read_byte(&kBoot[s - kBootRest]));
        return;
    }
    const uint8_t i = p.sent;
    if (i >= sizeof p.lcd) return;
    p.sent = uint8_t(i + 1);
    const uint8_t c = uint8_t(p.lcd[i]);
    lcd_write(c, !(c & 0x80));
}
}  // namespace

void panel_init() {
    lcd_init();
    Panel& p = panel();
    p.lcd[0] = char(0x80);   // set DDRAM address: line 1
    p.lcd[17] = char(0xC0);  // line 2
    p.id = ParamId::m;       // the dashboard's
}

__attribute__((noinline)) void panel_service() {  // one symbol: bench_firmware times it
    Panel& p = panel();
    // A step a tick: the sampler's millisecond phase (its low byte: one atomic read) has moved on.
    // (the low byte alone, not the volatile word's two loads: 6 B)
    const uint8_t phase = *reinterpret_cast<const volatile uint8_t*>(&sampler_detail::g_s.phase);
    if (phase == p.phase) return;
    p.phase = phase;
    const uint8_t t = ++p.tick;
    if (!(t & 7)) {
        // before the LCD byte: the lines have been inputs since the last one
        const uint8_t b = buttons_step();
        if (b) {
            act(p, b);
            p.field = 0;  // printed again at once
        }
        if (!t) {  // every 256 ms
            p.field = 0;
            // (counted down to 0, where it stays: tested by the sign after the decrement, 2 B less)
            const uint8_t left = uint8_t(p.note_left - 1);
            if (int8_t(left) >= 0) p.note_left = left;
        }
    }
    lcd_step(p);
    // A field (up to ~0.3 ms: a number's digits) is printed just after a tick, so it ends long before the
    // next one, and not in the millisecond of a sampling instant (phase 0: the conversion ends and the
    // control step runs in it): the panel never delays a control update.
    const uint8_t f = p.field;
    if (f < 4 && phase) {
        print_field(p, f);
    }
}

void panel_saved(uint8_t err) {
    Panel& p = panel();
    show_note(p, err);
    p.field = 0;
}
