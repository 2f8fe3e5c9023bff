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
constexpr uint8_t kRefreshSteps = 250;  // 0.25 s: the screen's values printed again
constexpr uint8_t kNoteSteps = 250;     // 4 refreshes: an "err N" or "saved" stays ~1 s
constexpr uint8_t kSaved = 0xFF;        // the note "saved" (else an err code)

// The screens in MENU order, by their parameters: the dashboard (m: moved in manual), the parameter
// screens, save (none: m as a filler).
const ParamId kScreenParam[] PROGMEM = {ParamId::m,  ParamId::w,    ParamId::kr,   ParamId::ti,
                                        ParamId::td, ParamId::tv,   ParamId::eps,  ParamId::algo,
                                        ParamId::mode, ParamId::m,  ParamId::m};
constexpr uint8_t kDashboard = 0, kSave = sizeof kScreenParam - 1, kScreens = kSave + 1;

// The power-on sequence (HD44780 datasheet, figure 24), a nibble a step: 3 (then >= 4.1 ms), 3 (>= 100
// us), 3, 2: 4-bit; then function set 0x28 (2 lines), display on 0x0C (no cursor), entry mode 0x06. No
// clear: every character is written anyway.
const uint8_t kInit[] PROGMEM = {0x33, 0x32, 0x28, 0x0C, 0x06};
constexpr uint8_t kInitNibbles = 2 * sizeof kInit;
constexpr uint8_t kPowerOnSteps = 50;  // > 40 ms after the supply (15 ms at 4.5 V)

const char kModeWords[] PROGMEM = "MAN\0AUTO";

struct Panel {
    char screen[32];    // the two lines as the fields print them
    char lcd[32];       // what the LCD shows (0: not known: after reset)
    uint8_t phase;      // the sampler's phase (ms since the last sampling instant, low byte) at this step
    uint8_t wait;       // steps still to wait in the power-on sequence
    uint8_t init;       // nibbles of kInit written
    uint8_t scan;       // where the search for a character to write goes on
    bool dirty;         // screen may differ from lcd (a field printed since the last search found none)
    uint8_t ddram;      // the LCD's address counter (0xFF: not known)
    uint8_t shown;      // the screen
    ParamId id;         // its parameter (the dashboard's: m, moved in manual)
    uint8_t field;      // the next field to print (a screen is printed again from field 0)
    uint8_t refresh;    // steps to the next printing
    uint8_t note;       // 0: none; kSaved; else "err N" in place of the value
    uint8_t note_left;  // steps the note still shows
} g_p;

bool automatic() { return uint8_t(control_params().get(ParamId::mode)) != 0; }  // 0..1: the low byte

void show_note(Panel& p, uint8_t note) {
    p.note = note;
    p.note_left = kNoteSteps;
}

// A parameter or the mode changed by the panel: through control_set() like the shell's `set`, logged
// with the panel as the source; a value beyond the parameter's range is refused as the shell's parser
// refuses it (err 2).
void change(Panel& p, ParamId id, int32_t v) {
    uint8_t e = uint8_t(Err::out_of_range);
    if (param_in_range(id, v)) {
        g_event_source = kEventFromPanel;
        const Status s = control_set(id, v);
        g_event_source = 0;
        if (s == Status::ok) return;
        e = law_error(s);
    }
    show_note(p, e);
}

// MINUS/PLUS: the previous/next choice, or one raw unit (0.001), x10 every 0.8 s held (8 repeats) up
// to 1.000.
const uint16_t kSteps[] PROGMEM = {1, 10, 100, 1000};
void step_param(Panel& p, bool up) {
    const ParamId id = p.id;
    uint8_t k = 0;
    if (!param_is_enum(id)) {
        k = uint8_t(buttons_repeats() >> 3);
        if (k > 3) k = 3;
    }
    const int32_t d = pgm_read_word(&kSteps[k]);
    const int32_t v = control_params().get(id);
    change(p, id, up ? v + d : v - d);
}

void act(Panel& p, uint8_t b) {
    const uint8_t s = p.shown;
    if (b & kMenu) {
        const uint8_t next = uint8_t(s + 1 == kScreens ? kDashboard : s + 1);
        p.shown = next;
        p.id = ParamId(pgm_read_byte(&kScreenParam[next]));
        p.note = 0;
        return;  // (with another button: that one is for the screen it was pressed on: ignored)
    }
    if (s == kSave) {
        if (b & kOk) show_note(p, shell_save_for_panel() ? 0 : uint8_t(Err::busy));  // "saved": panel_saved()
        return;
    }
    if (s == kDashboard) {
        const bool on = automatic();
        if (b & kOk) return change(p, ParamId::mode, !on);  // bumpless, as the shell's `mode`
        if (on) return;  // S2/S3 move m in manual only
    }
    if (b & (kMinus | kPlus)) step_param(p, b & kPlus);
}

// Field f of the screen: the dashboard has four of 8 characters (w, y, m, the mode), the others two
// lines. Written over in place (blanks only after the text: no flicker).
void print_field(Panel& p, uint8_t f) {
    const uint8_t s = p.shown;
    const uint8_t width = s == kDashboard ? 8 : 16;
    char* const start = p.screen + f * width;
    g_text_to = start;
    if (s == kDashboard) {
        const Sample& smp = shell_sample();
        if (f < 3) {
            line_c(char(pgm_read_byte(PSTR("wym") + f)));
            line_fixed(counts_to_mv(uint16_t((&smp.w)[f])), 3);  // w, y, u in a row (shell.cpp)
            line_c('V');
        } else {
            line_P(word_at(kModeWords, automatic()));  // the mode in force (the step's lags up to T_v)
            line_c(' ');
            line_c(smp.sat > 0 ? '^' : smp.sat < 0 ? 'v' : ' ');
        }
    } else if (f == 0) {
        line_P(s == kSave ? PSTR("save?") : param_name(p.id));
    } else if (p.note) {
        if (p.note == kSaved) line_P(PSTR("saved"));
        else line_err(p.note);
    } else if (s == kSave) {
        line_P(PSTR("S4=yes"));
    } else {
        put_param_value(p.id);
    }
    while (g_text_to != start + width) line_c(' ');
    g_text_to = nullptr;
    p.dirty = true;
}

// The next byte to the LCD: the next character of the screen the LCD does not show yet, after its DDRAM
// address when the LCD's counter is elsewhere. Only changes are written, so the LCD is quiet while the
// screen stays the same (and the harness sees a settled screen).
void lcd_step(Panel& p) {
    if (!p.dirty) return;
    uint8_t i = p.scan;
    for (uint8_t n = sizeof p.screen; p.screen[i] == p.lcd[i]; i = uint8_t((i + 1) & 31))
        if (!--n) {  // all written
            p.dirty = false;
            return;
        }
    p.scan = i;
    const uint8_t a = uint8_t((i & 16) << 2 | (i & 15));  // line 2 at 0x40
    if (p.ddram != a) {
        lcd_write(uint8_t(0x80 | a), false);  // set DDRAM address
        p.ddram = a;
        return;
    }
    const char c = p.screen[i];
    lcd_write(uint8_t(c), true);
    p.lcd[i] = c;
    p.ddram = uint8_t(a + 1);  // (after column 15: 0x10, not line 2's 0x40)
}
}  // namespace

void panel_init() {
    lcd_init();
    g_p.wait = kPowerOnSteps;
    g_p.ddram = 0xFF;
    g_p.id = ParamId::m;  // the dashboard's
}

__attribute__((noinline)) void panel_service() {  // one symbol: bench_firmware times it
    Panel& p = g_p;
    // A step a tick: the sampler's millisecond phase (its low byte: one atomic read) has moved on.
    const uint8_t phase = uint8_t(sampler_detail::g_s.phase);
    if (phase == p.phase) return;
    p.phase = phase;
    const uint8_t b = buttons_step();  // first: the lines have been inputs since the last LCD byte
    if (p.wait) {
        --p.wait;
    } else if (p.init < kInitNibbles) {
        const uint8_t n = pgm_read_byte(&kInit[p.init >> 1]);
        lcd_nibble(p.init & 1 ? n & 0x0F : n >> 4);
        if (p.init++ == 0) p.wait = 5;  // >= 4.1 ms after the first
    } else {
        lcd_step(p);
    }
    if (b) {
        act(p, b);
        p.field = 0;  // printed again at once
    }
    if (p.note_left && !--p.note_left) {
        p.note = 0;
        p.field = 0;
    }
    if (!--p.refresh) {
        p.refresh = kRefreshSteps;
        p.field = 0;
    }
    // A field (up to ~0.3 ms: a number's digits) is printed just after a tick, so it ends long before the
    // next one, and not in the millisecond of a sampling instant (phase 0: the conversion ends and the
    // control step runs in it): the panel never delays a control update.
    const uint8_t f = p.field;
    if (f < (p.shown == kDashboard ? 4 : 2) && phase) {
        p.field = uint8_t(f + 1);
        print_field(p, f);
    }
}

void panel_saved(uint8_t err) {
    g_p.note = err ? err : kSaved;
    g_p.note_left = kNoteSteps;
    g_p.field = 0;
}
