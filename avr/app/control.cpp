#include "control.hpp"

#include "../drivers/uart.hpp"
#include "event_log.hpp"
#include "sampler.hpp"
#include "text.hpp"

#include <avr/pgmspace.h>

using namespace pscontrol;

namespace {
Controller g_ctl;
ParamSet g_params;
uint16_t g_log_every, g_log_count, g_log_dropped;
uint32_t g_last_sat_event_ms;  // saturation events are logged at most every kSatEventMs
uint32_t g_uptime_ms;
constexpr uint32_t kSatEventMs = 10000;  // EEPROM wear: <= 8640 ring writes a day
ControlStatus g_last;

// The sampler, the mode and the manual output follow the set; the law only when it changed.
Status apply(ParamSet p, bool law_changed) {
    if (law_changed) {
        const Status s = g_ctl.configure(param_algorithm(p), controller_params(p));
        if (s != Status::ok) return s;
    }
    sampler_configure(uint16_t(p.get(ParamId::tv)),
                      p.get(ParamId::wsrc) == int32_t(SetpointSource::potentiometer));
    const Mode mode = p.get(ParamId::mode) ? Mode::automatic : Mode::manual;
    const bool to_manual = mode == Mode::manual && g_ctl.mode() != Mode::manual;
    g_ctl.set_mode(mode);
    if (to_manual)  // bumpless: the manual output starts where automatic left it
        p.set(ParamId::m, counts_to_mv(g_ctl.manual_output()));
    else
        g_ctl.set_manual_output(mv_to_counts(p.get(ParamId::m)));
    g_params = p;
    return Status::ok;
}

bool is_law(ParamId id) {
    return id == ParamId::algo || id == ParamId::kr || id == ParamId::ti || id == ParamId::td || id == ParamId::tv;
}

void data_line(const Sample& s, int16_t w, int16_t u) {
    // n, w, y, m, e in mV, mode, saturation: label:value pairs (Arduino Serial Plotter, <= 8)
    const int16_t w_mv = int16_t(counts_to_mv(w)), y_mv = int16_t(counts_to_mv(s.y));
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
    line_u(counts_to_mv(u));
    line_P(PSTR(",e:"));
    line_i(w_mv - y_mv);
    line_P(PSTR(",mode:"));
    line_c(g_ctl.mode() == Mode::automatic ? '1' : '0');
    line_P(PSTR(",sat:"));
    line_i(g_ctl.saturation());
    if (!line_send()) ++g_log_dropped;
}
}  // namespace

void control_init(const ParamSet& p) {
    g_last_sat_event_ms = g_uptime_ms - kSatEventMs;  // the first one is logged
    g_ctl.set_limits(0, 1024);
    if (apply(p, true) != Status::ok) {  // a stored set the law refuses (cannot happen for a valid record): defaults
        ParamSet d;
        default_params(d);
        apply(d, true);
    }
    g_ctl.reset(g_ctl.mode() == Mode::manual ? mv_to_counts(g_params.get(ParamId::m)) : 0);
}

const ParamSet& control_params() { return g_params; }

Status control_set(ParamId id, int32_t raw) {
    ParamSet p = g_params;
    p.set(id, raw);
    const Status err = apply(p, is_law(id));
    if (err != Status::ok) return err;
    if (id == ParamId::mode) event(raw ? EventKind::mode_auto : EventKind::mode_manual);
    else event(EventKind::param_changed, uint8_t(id));
    return Status::ok;
}

Status control_replace(const ParamSet& p) { return apply(p, true); }

void control_set_log_every(uint16_t n) {
    g_log_every = n;
    g_log_count = 0;
}

void control_service() {
    Sample s;
    if (!sampler_take(s)) return;
    events_note_sample(s.n);
    const int16_t w = g_params.get(ParamId::wsrc) == int32_t(SetpointSource::potentiometer)
                          ? int16_t(s.pot)
                          : mv_to_counts(g_params.get(ParamId::w));
    const int8_t sat_before = g_ctl.saturation();
    const int16_t u = g_ctl.update(w, int16_t(s.y));
    const uint32_t delay = (uint32_t(g_params.get(ParamId::eps)) * uint32_t(g_params.get(ParamId::tv)) + 500) / 1000;
    sampler_apply(uint16_t(u), s.at_ms, uint16_t(delay));
    const int8_t sat = g_ctl.saturation();
    g_uptime_ms += uint32_t(g_params.get(ParamId::tv));
    // Saturation can come and go every sample in a badly tuned loop: log it at most every 10 s so the
    // EEPROM ring is not worn out (a cell lasts 100 000 writes).
    if (sat != sat_before && g_uptime_ms - g_last_sat_event_ms >= kSatEventMs) {
        g_last_sat_event_ms = g_uptime_ms;
        event(sat > 0 ? EventKind::sat_high : sat < 0 ? EventKind::sat_low : EventKind::sat_left);
    }
    g_last = {s.n, w, int16_t(s.y), u, sat, g_ctl.mode(), g_log_dropped};
    if (g_log_every && ++g_log_count >= g_log_every) {
        g_log_count = 0;
        data_line(s, w, u);
    }
}

ControlStatus control_status() {
    ControlStatus c = g_last;
    c.mode = g_ctl.mode();
    c.log_dropped = g_log_dropped;
    return c;
}
