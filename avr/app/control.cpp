#include "control.hpp"

#include "event_log.hpp"
#include "sampler.hpp"
#include "text.hpp"

using namespace pscontrol;

namespace {
constexpr uint16_t kSatEventMs = 10000;  // EEPROM wear: <= 8640 ring writes a day

// One struct behind one pointer: the fields are reached by displacement (LDD/STD), not 4-byte LDS/STS.
// What a sample needs is worked out when the set changes, not every sample (no 32-bit division there).
struct Control {
    Controller ctl;
    ParamSet params;
    int16_t w;          // the UART setpoint in counts
    bool pot;           // the setpoint comes from the potentiometer
    uint16_t delay_ms;  // eps * T_v, rounded
    uint16_t tv_ms;
    uint16_t quiet_ms;  // since the last saturation event, counting up to kSatEventMs
    Sample last;
    bool fresh;         // `last` not taken yet
} g_c;

__attribute__((noinline)) int16_t counts_of(ParamId id) { return mv_to_counts(g_c.params.get(id)); }

// The law of a set, configured only if it is valid: Status::ok, else the law's refusal.
Status configure(const ParamSet& p) { return g_c.ctl.configure(param_algorithm(p), controller_params(p)); }

// The sampler, the setpoint, the mode and the manual output follow the set in force.
void apply() {
    Control& c = g_c;
    ParamSet& p = c.params;
    c.tv_ms = uint16_t(p.get(ParamId::tv));
    c.pot = p.get(ParamId::wsrc) == int32_t(SetpointSource::potentiometer);
    sampler_configure(c.tv_ms, c.pot);
    c.delay_ms = uint16_t((uint32_t(p.get(ParamId::eps)) * c.tv_ms + 500) / 1000);
    c.w = counts_of(ParamId::w);
    const Mode mode = p.get(ParamId::mode) ? Mode::automatic : Mode::manual;
    const bool to_manual = mode == Mode::manual && c.ctl.mode() != Mode::manual;
    c.ctl.set_mode(mode);
    if (to_manual)  // bumpless: the manual output starts where automatic left it
        p.set(ParamId::m, counts_to_mv(c.ctl.manual_output()));
    else
        c.ctl.set_manual_output(counts_of(ParamId::m));
}

bool is_law(ParamId id) { return id <= ParamId::tv && id != ParamId::mode; }  // algo kr ti td tv
static_assert(uint8_t(ParamId::algo) == 0 && uint8_t(ParamId::mode) == 1 && uint8_t(ParamId::tv) == 5,
              "is_law() relies on the parameter order");
}  // namespace

void control_init(const ParamSet& p) {
    Control& c = g_c;
    c.quiet_ms = kSatEventMs;  // the first one is logged
    c.ctl.set_limits(0, 1024);
    if (control_replace(p) != Status::ok) {  // a stored set the law refuses (cannot happen for a valid record): defaults
        default_params(c.params);
        configure(c.params);
        apply();
    }
    c.ctl.reset(c.ctl.mode() == Mode::manual ? counts_of(ParamId::m) : 0);
}

const ParamSet& control_params() { return g_c.params; }

Status control_set(ParamId id, int32_t raw) {
    if (is_law(id)) {
        ParamSet p = g_c.params;
        p.set(id, raw);
        const Status err = configure(p);
        if (err != Status::ok) return err;
    }
    g_c.params.set(id, raw);
    apply();
    if (id == ParamId::mode) event(raw ? EventKind::mode_auto : EventKind::mode_manual);
    else event(EventKind::param_changed, uint8_t(id));
    return Status::ok;
}

Status control_replace(const ParamSet& p) {
    const Status err = configure(p);
    if (err != Status::ok) return err;
    g_c.params = p;
    apply();
    return Status::ok;
}

void control_service() {
    Control& c = g_c;
    Reading r;
    if (!sampler_take(r)) return;
    events_note_sample(r.n);
    const int16_t w = c.pot ? int16_t(r.pot) : c.w;
    const int8_t sat_before = c.ctl.saturation();
    const int16_t u = c.ctl.update(w, int16_t(r.y));
    sampler_apply(uint16_t(u), r.at_ms, c.delay_ms);
    const int8_t sat = c.ctl.saturation();
    // Saturation can come and go every sample in a badly tuned loop: log it at most every 10 s so the
    // EEPROM ring is not worn out (a cell lasts 100 000 writes).
    if (c.quiet_ms < kSatEventMs) c.quiet_ms = uint16_t(c.quiet_ms + c.tv_ms);  // T_v <= 10 s: no overflow
    if (sat != sat_before && c.quiet_ms >= kSatEventMs) {
        c.quiet_ms = 0;
        event(sat > 0 ? EventKind::sat_high : sat < 0 ? EventKind::sat_low : EventKind::sat_left);
    }
    c.last = {r.n, w, int16_t(r.y), u, sat, c.ctl.mode() == Mode::automatic};
    c.fresh = true;
}

bool control_take_sample(Sample& s) {
    Control& c = g_c;
    if (!c.fresh) return false;
    c.fresh = false;
    s = c.last;
    return true;
}
