#include "shell.hpp"

#include <avr/pgmspace.h>
#include <string.h>

#include "../drivers/bootloader.hpp"
#include "../drivers/reset_cause.hpp"
#include "../drivers/uart.hpp"
#include "boot_layout.h"
#include "control.hpp"
#include "event_log.hpp"
#include "sampler.hpp"
#include "store.hpp"
#include "text.hpp"
#include "version.hpp"

using namespace pscontrol;

namespace {

constexpr uint8_t kInputMax = 64;

char g_in[kInputMax + 1];
uint8_t g_len;
bool g_overlong, g_bad_char, g_listing;
Sample g_last;  // the latest control step (status)
uint16_t g_log_every, g_log_count, g_log_dropped;

// Commands, in the order of the switch in run(); "\0"-separated in flash.
enum Cmd : uint8_t { c_get, c_set, c_mode, c_status, c_save, c_load, c_defaults, c_events, c_log, c_version,
                     c_help, c_boot, c_none };
const char kCommands[] PROGMEM =
    "get\0set\0mode\0status\0save\0load\0defaults\0events\0log\0version\0help\0boot\0";

uint8_t lookup(const char* word, const char* table, uint8_t count) {
    const char* t = table;
    for (uint8_t i = 0; i < count; ++i) {
        if (strcmp_P(word, t) == 0) return i;
        t += strlen_P(t) + 1;
    }
    return count;
}

void ok() {
    line_begin();
    line_P(PSTR("ok"));
}

void err(const char* flash_reason) {
    line_begin();
    line_P(PSTR("err "));
    line_P(flash_reason);
    line_send();
}

void put_param(ParamId id) {
    line_c(' ');
    line_s(param_info(id).name);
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

void set_param(const char* name, const char* value) {
    ParamId id;
    if (!find_param(name, id)) return err(PSTR("unknown parameter"));
    int32_t raw;
    const ParseResult r = parse_param(id, value, raw);
    if (r != ParseResult::ok) return err(parse_result_text(r));
    if (const char* e = control_set(id, raw)) return err(e);
    ok();
    put_param(id);
    line_send();
}

void data_line(const Sample& s) {
    // n, w, y, m, e in mV, mode, saturation: label:value pairs (Arduino Serial Plotter, <= 8)
    const int16_t w_mv = int16_t(counts_to_mv(s.w)), y_mv = int16_t(counts_to_mv(s.y));
    line_begin();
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
    // never delays control: written whole or not at all (a command is read only when a whole reply
    // fits, so replies are not starved)
    if (!line_send()) ++g_log_dropped;
}

void status() {
    // at most 108 characters: "ok mode=manual w=5000 y=5000 m=5000 sat=-1 n=4294967295
    // drop=65535,65535,65535,65535,65535 reset=brown-out" (the algorithm: get algo)
    const Sample& s = g_last;
    ok();
    put_param(ParamId::mode);
    line_P(PSTR(" w="));
    line_u(counts_to_mv(s.w));
    line_P(PSTR(" y="));
    line_u(counts_to_mv(s.y));
    line_P(PSTR(" m="));
    line_u(counts_to_mv(s.u));
    line_P(PSTR(" sat="));
    line_i(s.sat);
    line_P(PSTR(" n="));
    line_u(s.n);
    line_P(PSTR(" drop="));
    line_u(uart_rx_dropped());
    line_c(',');
    line_u(uart_tx_dropped());
    line_c(',');
    line_u(g_log_dropped);
    line_c(',');
    line_u(events_lost());
    line_c(',');
    line_u(sampler_overruns());
    line_P(PSTR(" reset="));
    const uint8_t f = reset_flags();
    line_P(f & BOOT_REQUESTED ? PSTR("bootloader") : f & 0x01 ? PSTR("power-on") : f & 0x04 ? PSTR("brown-out") : f & 0x02 ? PSTR("external")
                                                                   : f & 0x08 ? PSTR("watchdog") : PSTR("unknown"));
    line_send();
}

void list_more() {
    while (g_listing && uart_tx_free() >= 48) {
        Event e;
        if (!events_list_next(e)) {
            g_listing = false;
            return;
        }
        char name[16];
        event_name_copy(e.kind, name);
        line_begin();
        line_P(PSTR("ev seq="));
        line_u(e.seq);
        line_P(PSTR(" n="));
        line_u(e.sample);
        line_c(' ');
        line_s(name);
        if (e.kind == EventKind::param_changed) {
            line_c(' ');
            line_s(param_info(ParamId(e.arg < kParamCount ? e.arg : 0)).name);
        } else if (e.arg) {
            line_P(PSTR(" arg="));
            line_u(e.arg);
        }
        line_send();
    }
}

bool parse_count(const char* s, uint16_t& n) {
    uint32_t v = 0;
    if (!*s) return false;
    for (; *s; ++s) {
        if (*s < '0' || *s > '9' || v > 10000) return false;
        v = v * 10 + uint8_t(*s - '0');
    }
    n = uint16_t(v);
    return v >= 1 && v <= 10000;
}

void run(char* line) {
    char* s = line;
    char* word = next_word(s);
    if (!word) return;  // an empty line gets no reply
    char* a = next_word(s);
    char* b = next_word(s);
    if (next_word(s)) return err(PSTR("too many arguments"));
    const uint8_t cmd = lookup(word, kCommands, c_none);
    const bool needs_a = cmd == c_set || cmd == c_mode || cmd == c_log;
    if (needs_a && !a) return err(PSTR("missing argument"));
    if (cmd == c_set && !b) return err(PSTR("missing argument"));
    if (b && cmd != c_set && cmd != c_log) return err(PSTR("too many arguments"));
    if (a && !needs_a && cmd != c_get && cmd != c_none) return err(PSTR("too many arguments"));
    switch (cmd) {
        case c_get:
            if (a) {
                ParamId id;
                if (!find_param(a, id)) return err(PSTR("unknown parameter"));
                ok();
                put_param(id);
            } else {
                ok();
                for (uint8_t i = 0; i < kParamCount; ++i) put_param(ParamId(i));
            }
            line_send();
            return;
        case c_set: return set_param(a, b);
        case c_mode: return set_param("mode", a);
        case c_status: return status();
        case c_save:
            // "ok saved" follows when the record is written and verified (shell_service)
            if (!store_save_begin(control_params())) err(PSTR("busy"));
            return;
        case c_load: {
            ParamSet p;
            StoreState st;
            if (!store_load(p, st)) return err(PSTR("no valid record"));
            if (const char* e = control_replace(p)) return err(e);
            event(EventKind::loaded, uint8_t(st.newest));
            ok();
            line_P(PSTR(" loaded slot="));
            line_u(uint8_t(st.newest));
            line_P(PSTR(" seq="));
            line_u(st.seq[st.newest]);
            line_send();
            return;
        }
        case c_defaults: {
            ParamSet p;
            default_params(p);
            if (const char* e = control_replace(p)) return err(e);
            event(EventKind::defaults);
            ok();
            line_P(PSTR(" defaults"));
            line_send();
            return;
        }
        case c_events:
            ok();
            line_P(PSTR(" events="));
            line_u(events_count());
            line_send();
            events_list_begin();
            g_listing = true;
            return;
        case c_log: {
            uint16_t every;
            if (!strcmp_P(a, PSTR("on")) && !b) every = 1;
            else if (!strcmp_P(a, PSTR("off")) && !b) every = 0;
            else if (!strcmp_P(a, PSTR("every")) && b) {
                if (!parse_count(b, every)) return err(PSTR("bad count (1..10000)"));
            } else {
                return err(PSTR("expected on, off or every N"));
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
            line_P(PSTR(" pscontrol " PSCONTROL_VERSION));
            line_send();
            return;
        case c_help:
            ok();
            line_P(PSTR(" help version status get [NAME] set NAME VALUE mode auto|manual save load defaults "
                        "events log on|off|every N boot"));
            line_send();
            return;
        case c_boot:
            if (!bootloader_present()) return err(PSTR("no bootloader"));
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
            return err(PSTR("unknown command"));
    }
}

}  // namespace

void shell_init() { g_len = 0; }

void shell_service() {
    if (control_take_sample(g_last) && g_log_every && ++g_log_count >= g_log_every) {
        g_log_count = 0;
        data_line(g_last);
    }
    bool saved;
    uint8_t slot;
    uint16_t seq;
    if (store_service(saved, slot, seq)) {
        if (!saved) {
            err(PSTR("save failed (EEPROM did not verify)"));
        } else {
            event(EventKind::saved, slot);
            ok();
            line_P(PSTR(" saved slot="));
            line_u(slot);
            line_P(PSTR(" seq="));
            line_u(seq);
            line_send();
        }
    }
    list_more();
    // Input is taken only while a whole reply fits: the RX buffer waits (and drops, counted, on a flood).
    char c;
    while (!g_listing && uart_tx_free() >= kLineMax + 2 && uart_get(c)) {
        if (c == '\n' || c == '\r') {
            if (g_overlong) err(PSTR("line too long"));
            else if (g_bad_char) err(PSTR("bad character"));
            else {
                g_in[g_len] = 0;
                run(g_in);
            }
            g_len = 0;
            g_overlong = g_bad_char = false;
        } else if (g_len >= kInputMax) {
            g_overlong = true;  // discard the rest of the line
        } else {
            // avrdude's STK500 sync ("0 ") at the start of a line: an upload is starting, reset into the
            // bootloader (its next syncs are answered there)
            if (g_len == 1 && g_in[0] == '0' && c == ' ' && bootloader_present()) bootloader_enter();
            if (uint8_t(c) < 0x20 || uint8_t(c) > 0x7E) g_bad_char = true;
            g_in[g_len++] = c;
        }
    }
}
