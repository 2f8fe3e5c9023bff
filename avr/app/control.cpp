#include "control.hpp"

#include "../drivers/flags.hpp"
#include "event_log.hpp"
#include "sampler.hpp"
#include "units.hpp"

using namespace pscontrol;

namespace {
constexpr uint16_t kSatEventMs = 10000;  // EEPROM wear: <= 8640 ring writes a day

// eps * T_v in ms, rounded; eps in thousandths 0..1000, T_v 1..10000 ms
uint16_t delay_of(uint16_t eps, uint16_t tv_ms) { return muldiv(eps, tv_ms, 500, 1000); }

constexpr bool delay_exact() {
    const uint32_t tvs[] = {1, 5, 37, 110, 999, 9999, 10000};
    for (uint32_t eps = 0; eps <= 1000; ++eps)
        for (uint32_t tv : tvs)
            if (muldiv_c(uint16_t(eps), uint16_t(tv), 500, 1000) != (eps * tv + 500) / 1000) return false;  // delay_of
    return true;
}
static_assert(delay_exact(), "the division-free delay equals the plain formula");

// One struct behind one pointer: the fields are reached by displacement (LDD/STD), not 4-byte LDS/STS.
// What a sample needs is worked out when the set changes, not every sample.
struct Control {  // the small fields first: LDD/STD reach displacements up to 63
    int16_t w;          // the UART setpoint in counts
    uint16_t tv_ms;
    uint16_t quiet_ms;  // since the last saturation event, counting up to kSatEventMs
    Sample last;        // flags::kStepFresh: not taken yet
    Controller ctl;
    ParamSet params;
};
// Zero-initialized and never constructed: the union's empty constructor skips Controller's member
// initializers, whose dynamic initialization cost ~110 B of code. control_init() sets everything they
// would (limits, coefficients, mode, output; Mode::manual is 0).
union ControlStorage {
    ControlStorage() {}
    Control c;
} g_storage;
Control& g_c = g_storage.c;

// The compiler cannot see through the asm, so it keeps &g_c in a pointer register (LDD/STD, 2 B).
Control& state() {
    Control* c = &g_c;
    asm("" : "+r"(c));
    return *c;
}


// The law of a set, configured only if it is valid: Status::ok, else the law's refusal. Every set here is
// within the table's ranges (param_in_range: the shell's and the panel's `set`, the record check; the
// defaults), which are the laws' ranges (param_table.cpp's rows are made of kKpMilliMax, kTiMsMax,
// kTdMsMax, kTsMsMax, and T_v >= 5 ms >= kTsMsMin): the law's own range check would never refuse.
Status configure(Control& c, const ParamSet& p) {
    return c.ctl.configure_in_range(param_algorithm(p), controller_params(p));
}

// The set's values by displacement from one pointer the compiler cannot see through (LDD, 2 B a byte),
// not an address worked out again for each parameter
ParamSet& params_of(Control& c) {
    ParamSet* p = &c.params;
    asm("" : "+r"(p));
    return *p;
}
uint16_t param16(const ParamSet& p, ParamId id) { return uint16_t(p.get(id)); }

// The sampler, the setpoint, the mode and the manual output follow the set in force.
void apply(Control& c) {
    ParamSet& p = params_of(c);
    const uint16_t tv = param16(p, ParamId::tv);
    c.tv_ms = tv;
    static_assert(uint8_t(SetpointSource::command) == 0 && uint8_t(SetpointSource::potentiometer) == 1,
                  "wsrc (0..1, range-checked before it gets here) is the flag");
    // the byte as it is, 0 or 1 (no 16-bit compare); the sampler's kReadPot flag, set from it, is also
    // the setpoint source for control_service()
    sampler_configure(tv, delay_of(param16(p, ParamId::eps), tv), uint8_t(p.get(ParamId::wsrc)));
    c.w = mv_to_counts(param16(p, ParamId::w));
    const Mode mode = Mode(uint8_t(p.get(ParamId::mode)));  // 0..1 (range-checked): Mode's values
    static_assert(uint8_t(Mode::manual) == 0 && uint8_t(Mode::automatic) == 1, "Mode's values");
    const bool to_manual = uint8_t(c.ctl.mode()) > uint8_t(mode);  // automatic -> manual
    c.ctl.set_mode(mode);
    if (to_manual)  // bumpless: the manual output starts where automatic left it
        p.v[uint8_t(ParamId::m)] = counts_to_mv(uint16_t(c.ctl.manual_output()));  // STDs (set(): 12 B)
    else
        c.ctl.set_manual_output(mv_to_counts(param16(p, ParamId::m)));
}

bool is_law(ParamId id) { return id <= ParamId::tv && id != ParamId::mode; }  // algo kr ti td tv
static_assert(uint8_t(ParamId::algo) == 0 && uint8_t(ParamId::mode) == 1 && uint8_t(ParamId::tv) == 5,
              "is_law() relies on the parameter order");
}  // namespace

void control_init(const ParamSet& p) {
    Control& c = state();
    c.quiet_ms = kSatEventMs;  // the first one is logged
    // no set_limits(): g_storage is zero-initialized, and the controller's zero state has the limits
    // 0 .. 1024 counts (0 .. 5 V)
    if (control_replace(p) != Status::ok) {  // a stored set the law refuses (cannot happen for a valid record): defaults
        default_params(c.params);
        control_replace(c.params);
    }
    c.ctl.reset(c.ctl.mode() == Mode::manual ? c.ctl.manual_output() : 0);
}

const ParamSet& control_params() { return g_c.params; }

Status control_set(ParamId id, int32_t raw) {
    Control& c = state();
    // r12, r13 marked used: the saved registers are then one run up to r29, which -mcall-prologues
    // saves and restores through libgcc's __prologue_saves__ (14 B), not 10 PUSHes and 10 POPs (40 B).
    // (Where LTO inlines it into main, as without the panel, nothing is saved: no effect.)
    asm volatile("" ::: "r12", "r13");
    const int32_t old = c.params.get(id);
    c.params.set(id, raw);
    if (is_law(id)) {
        const Status err = configure(c, c.params);
        if (err != Status::ok) {  // refused: nothing changed
            c.params.set(id, old);
            return err;
        }
    }
    apply(c);
    // the mode's event from the mode byte (0..1, range-checked by both callers), not from raw: raw is
    // then dead after the set, and the function saves fewer registers
    static_assert(uint8_t(EventKind::mode_manual) == uint8_t(EventKind::mode_auto) + 1, "6 - mode");
    EventKind k = EventKind::param_changed;
    uint8_t arg = uint8_t(id);
    if (id == ParamId::mode) {
        // the controller's mode byte (apply() has set it from the set's): LDD at Z+57, where the set's
        // byte is past LDD's reach (4 B)
        k = EventKind(uint8_t(EventKind::mode_manual) - uint8_t(c.ctl.mode()));
        arg = 0;
    }
    event(k, arg);
    return Status::ok;
}

Status control_replace(const ParamSet& p) {
    Control& c = g_c;  // a constant address here: smaller than the pointer (measured)
    const Status err = configure(c, p);
    if (err != Status::ok) return err;
    c.params = p;
    apply(c);
    // Status::ok loaded by an LDI it cannot see into: otherwise the compiler keeps err (0 here) in a
    // saved register across apply() to return it (6 B)
    uint8_t ok;
    asm("ldi %0, %1" : "=d"(ok) : "n"(uint8_t(Status::ok)));
    return Status(ok);
}

__attribute__((noinline)) void control_service() {
    Reading r;
    if (!sampler_take(r)) return;
    Control& c = state();
    Sample& s = c.last;
    events_note_sample(++s.n);
    s.w = flags::test(flags::kReadPot) ? int16_t(r.pot) : c.w;  // SBIS (a byte of its own: LDD, TST)
    s.y = int16_t(r.y);
    const int8_t sat_before = s.sat;  // the controller's saturation after the last update
    s.u = c.ctl.update(s.w, s.y);
    sampler_apply(uint16_t(s.u));
    const int8_t sat = c.ctl.saturation();
    s.sat = sat;
    static_assert(uint8_t(Mode::manual) == 0 && uint8_t(Mode::automatic) == 1, "the mode byte is the flag");
    s.automatic = uint8_t(c.ctl.mode());  // the byte as it is, 0 or 1 (no compare)
    // Saturation can come and go every sample in a badly tuned loop: log it at most every 10 s so the
    // EEPROM ring is not worn out (a cell lasts 100 000 writes).
    if (c.quiet_ms < kSatEventMs) c.quiet_ms = uint16_t(c.quiet_ms + c.tv_ms);  // T_v <= 10 s: no overflow
    if (sat != sat_before && c.quiet_ms >= kSatEventMs) {
        c.quiet_ms = 0;
        // sat 0: left; +1 high, -1 (0xFF) low: bit 0 says saturated, bit 7 low. SBRC/LDI pairs (as
        // reset_cause's decode), no branches (the compiler's: 16 B)
        uint8_t k;
        asm("ldi  %[k], %[left]\n\t"
            "sbrc %[sat], 0\n\t"
            "ldi  %[k], %[high]\n\t"
            "sbrc %[sat], 7\n\t"
            "ldi  %[k], %[low]"
            : [k] "=&d"(k)
            : [sat] "r"(sat), [left] "n"(uint8_t(EventKind::sat_left)), [high] "n"(uint8_t(EventKind::sat_high)),
              [low] "n"(uint8_t(EventKind::sat_low)));
        event(EventKind(k));
    }
    flags::set(flags::kStepFresh);
}

bool control_take_sample(Sample& s) {
    if (!flags::test(flags::kStepFresh)) return false;
    flags::clear(flags::kStepFresh);
    s = g_c.last;
    return true;
}
