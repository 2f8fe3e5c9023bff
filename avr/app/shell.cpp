#include "shell.hpp"

#include <avr/pgmspace.h>
#include <string.h>

#include "../drivers/reset_cause.hpp"
#include "../drivers/uart.hpp"
#include "control.hpp"
#include "event_log.hpp"
#include "store.hpp"
#include "text.hpp"
#include "version.hpp"

using namespace pscontrol;

namespace {

constexpr uint8_t kLineMax = 64;
constexpr uint8_t kReplyRoom = 130;  // a reply is only started when this much TX space is free

char g_line[kLineMax + 1];
uint8_t g_len;
bool g_overlong, g_bad_char;
bool g_listing;
char g_reply[kReplyRoom];

bool reply(const char* text) { return uart_write(text); }

void reply_err_P(const char* reason) {
    char* p = put_str_P(g_reply, PSTR("err "));
    p = put_str_P(p, reason);
    p = put_str_P(p, PSTR("\r\n"));
    *p = 0;
    reply(g_reply);
}

void reply_err(const char* reason) {
    char* p = put_str_P(g_reply, PSTR("err "));
    p = put_str(p, reason);
    p = put_str_P(p, PSTR("\r\n"));
    *p = 0;
    reply(g_reply);
}

char* put_param(char* p, ParamId id) {
    const ParamInfo info = param_info(id);
    p = put_str(p, info.name);
    *p++ = '=';
    char v[16];
    format_param(id, control_params().get(id), v);
    return put_str(p, v);
}

void reply_line(char* end) {
    end = put_str_P(end, PSTR("\r\n"));
    *end = 0;
    reply(g_reply);
}

char* next_word(char*& s) {
    while (*s == ' ') ++s;
    if (!*s) return nullptr;
    char* w = s;
    while (*s && *s != ' ') ++s;
    if (*s) *s++ = 0;
    return w;
}

const char* reset_name() {
    const uint8_t f = reset_flags();
    if (f & 0x01) return "power-on";
    if (f & 0x04) return "brown-out";
    if (f & 0x02) return "external";
    if (f & 0x08) return "watchdog";
    return "unknown";
}

void cmd_get(const char* name) {
    char* p = put_str_P(g_reply, PSTR("ok"));
    if (name) {
        ParamId id;
        if (!find_param(name, id)) return reply_err_P(PSTR("unknown parameter"));
        *p++ = ' ';
        p = put_param(p, id);
    } else {
        for (uint8_t i = 0; i < kParamCount; ++i) {
            *p++ = ' ';
            p = put_param(p, ParamId(i));
        }
    }
    reply_line(p);
}

void cmd_set(const char* name, const char* value) {
    ParamId id;
    if (!name || !value) return reply_err_P(PSTR("missing argument"));
    if (!find_param(name, id)) return reply_err_P(PSTR("unknown parameter"));
    int32_t raw;
    const ParseResult r = parse_param(id, value, raw);
    if (r != ParseResult::ok) return reply_err(parse_result_text(r));
    if (const char* err = control_set(id, raw)) return reply_err(err);
    char* p = put_str_P(g_reply, PSTR("ok "));
    reply_line(put_param(p, id));
}

void cmd_status() {
    const ControlStatus s = control_status();
    char v[16];
    char* p = put_str_P(g_reply, PSTR("ok mode="));
    p = put_str_P(p, s.mode == Mode::automatic ? PSTR("auto") : PSTR("manual"));
    p = put_str_P(p, PSTR(" algo="));
    format_param(ParamId::algo, control_params().get(ParamId::algo), v);
    p = put_str(p, v);
    p = put_str_P(p, PSTR(" w_mV="));
    p = put_u32(p, counts_to_mv(s.w));
    p = put_str_P(p, PSTR(" y_mV="));
    p = put_u32(p, counts_to_mv(s.y));
    p = put_str_P(p, PSTR(" m_mV="));
    p = put_u32(p, counts_to_mv(s.u));
    p = put_str_P(p, PSTR(" sat="));
    p = put_i32(p, s.sat);
    p = put_str_P(p, PSTR(" n="));
    p = put_u32(p, s.n);
    p = put_str_P(p, PSTR(" rx_drop="));
    p = put_u32(p, uart_rx_dropped());
    p = put_str_P(p, PSTR(" tx_drop="));
    p = put_u32(p, uart_tx_dropped());
    p = put_str_P(p, PSTR(" reset="));
    p = put_str(p, reset_name());
    reply_line(p);
}

void cmd_events() {
    char* p = put_str_P(g_reply, PSTR("ok events="));
    p = put_u32(p, events_count());
    reply_line(p);
    events_list_begin();
    g_listing = true;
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
        char* p = put_str_P(g_reply, PSTR("ev seq="));
        p = put_u32(p, e.seq);
        p = put_str_P(p, PSTR(" n="));
        p = put_u32(p, e.sample);
        *p++ = ' ';
        p = put_str(p, name);
        if (e.kind == EventKind::param_changed) {
            *p++ = ' ';
            p = put_str(p, param_info(ParamId(e.arg < kParamCount ? e.arg : 0)).name);
        } else if (e.kind == EventKind::saved || e.kind == EventKind::loaded || e.kind == EventKind::eeprom_corrupt) {
            p = put_str_P(p, PSTR(" arg="));
            p = put_u32(p, e.arg);
        }
        reply_line(p);
    }
}

void cmd_load() {
    ParamSet p;
    StoreState st;
    if (!store_load(p, st)) return reply_err_P(PSTR("no valid record"));
    if (const char* err = control_replace(p)) return reply_err(err);
    event(EventKind::loaded, uint8_t(st.newest));
    char* o = put_str_P(g_reply, PSTR("ok loaded slot="));
    o = put_u32(o, uint32_t(st.newest));
    o = put_str_P(o, PSTR(" seq="));
    reply_line(put_u32(o, st.seq[st.newest]));
}

void cmd_log(const char* a, const char* b) {
    if (!a) return reply_err_P(PSTR("missing argument"));
    uint16_t every;
    if (!strcmp_P(a, PSTR("on"))) {
        every = 1;
    } else if (!strcmp_P(a, PSTR("off"))) {
        every = 0;
    } else if (!strcmp_P(a, PSTR("every"))) {
        if (!b) return reply_err_P(PSTR("missing argument"));
        uint32_t n = 0;
        for (const char* c = b; *c; ++c) {
            if (*c < '0' || *c > '9' || n > 100000) return reply_err_P(PSTR("bad number"));
            n = n * 10 + uint32_t(*c - '0');
        }
        if (!*b) return reply_err_P(PSTR("bad number"));
        if (n < 1 || n > 10000) return reply_err_P(PSTR("out of range"));
        every = uint16_t(n);
    } else {
        return reply_err_P(PSTR("expected on, off or every N"));
    }
    control_set_log_every(every);
    char* p = put_str_P(g_reply, PSTR("ok log every="));
    reply_line(put_u32(p, every));
}

void run(char* line) {
    char* s = line;
    char* cmd = next_word(s);
    if (!cmd) return;  // empty line: no reply
    char* a = next_word(s);
    char* b = next_word(s);
    if (next_word(s)) return reply_err_P(PSTR("too many arguments"));
    if (!strcmp_P(cmd, PSTR("get"))) {
        if (b) return reply_err_P(PSTR("too many arguments"));
        cmd_get(a);
    } else if (!strcmp_P(cmd, PSTR("set"))) {
        cmd_set(a, b);
    } else if (!strcmp_P(cmd, PSTR("mode"))) {
        if (!a) return reply_err_P(PSTR("missing argument"));
        if (b) return reply_err_P(PSTR("too many arguments"));
        cmd_set("mode", a);
    } else if (!strcmp_P(cmd, PSTR("status"))) {
        cmd_status();
    } else if (!strcmp_P(cmd, PSTR("save"))) {
        if (!store_save_begin(control_params())) return reply_err_P(PSTR("busy"));
        // the "ok saved" reply follows when the record is written and verified (see shell_service)
    } else if (!strcmp_P(cmd, PSTR("load"))) {
        cmd_load();
    } else if (!strcmp_P(cmd, PSTR("defaults"))) {
        ParamSet p;
        default_params(p);
        if (const char* err = control_replace(p)) return reply_err(err);
        event(EventKind::defaults);
        reply("ok defaults\r\n");
    } else if (!strcmp_P(cmd, PSTR("events"))) {
        cmd_events();
    } else if (!strcmp_P(cmd, PSTR("log"))) {
        cmd_log(a, b);
    } else if (!strcmp_P(cmd, PSTR("version"))) {
        reply_line(put_str_P(put_str_P(g_reply, PSTR("ok pscontrol ")), PSTR(PSCONTROL_VERSION)));
    } else if (!strcmp_P(cmd, PSTR("help"))) {
        reply_line(put_str_P(g_reply, PSTR("ok commands: help version status get [NAME] set NAME VALUE mode auto|manual "
                                           "save load defaults events log on|off|every N boot")));
    } else if (!strcmp_P(cmd, PSTR("boot"))) {
        reply_err_P(PSTR("no bootloader in this build"));
    } else {
        reply_err_P(PSTR("unknown command"));
    }
}

}  // namespace

void shell_init() { g_len = 0; }

void shell_service() {
    bool ok;
    uint8_t slot;
    uint16_t seq;
    if (store_service(ok, slot, seq)) {
        if (ok) {
            event(EventKind::saved, slot);
            char* p = put_str_P(g_reply, PSTR("ok saved slot="));
            p = put_u32(p, slot);
            p = put_str_P(p, PSTR(" seq="));
            reply_line(put_u32(p, seq));
        } else {
            reply_err_P(PSTR("save failed (EEPROM did not verify)"));
        }
    }
    list_more();
    // Take input only while a reply would fit: the RX buffer waits (and drops, counted, on a flood).
    char c;
    while (!g_listing && uart_tx_free() >= kReplyRoom && uart_get(c)) {
        if (c == '\n' || c == '\r') {
            if (g_overlong) {
                reply_err_P(PSTR("line too long"));
            } else if (g_bad_char) {
                reply_err_P(PSTR("bad character"));
            } else {
                g_line[g_len] = 0;
                run(g_line);
            }
            g_len = 0;
            g_overlong = g_bad_char = false;
        } else if (g_len >= kLineMax) {
            g_overlong = true;  // keep discarding until the end of the line
        } else {
            if (uint8_t(c) < 0x20 || uint8_t(c) > 0x7E) g_bad_char = true;
            g_line[g_len++] = c;
        }
    }
}
