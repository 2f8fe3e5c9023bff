#include "pscontrol/controller.hpp"

namespace pscontrol {

// After c_ changed (checked): the next sample re-tracks, so a parameter or algorithm change is bumpless.
// pid: has_derivative(a), from the caller: configure_in_range() works it out once for itself and the
// design_in_range() inlined into it (computed in each, it was there twice: 12 B).
void Controller::installed(Algorithm a, bool pid) {
    terms_ = uint8_t(2 + pid);  // only the PID laws have b2 (check())
    alg_ = a;
    synced_ = 0;
}

Status Controller::configure(Algorithm a, const ControllerParams& p) {
    const Status s = check_ranges(p);
    return s == Status::ok ? configure_in_range(a, p) : s;
}

Status Controller::configure_in_range(Algorithm a, const ControllerParams& p) {
    const bool pid = has_derivative(a);
    const Status s = design_in_range(a, p, c_);  // writes c_ only when it returns ok
    if (s == Status::ok) installed(a, pid);
    return s;
}

Status Controller::set_coefficients(Algorithm a, const Coefficients& c) {
    const Status s = check(a, c);
    if (s == Status::ok) {
        c_ = c;
        installed(a, has_derivative(a));
    }
    return s;
}

Status Controller::set_limits(int16_t lo, int16_t hi) {
    if (lo > hi || lo < -kSignalMax || hi > kSignalMax) return Status::limits_invalid;
    lo_ = lo;
    hi_x_ = int16_t(hi ^ kSignalMax);
    u_[0] = clamp32(u_[0], to_q16(lo), to_q16(hi));
    set_manual_output(manual_);
    synced_ = 0;
    return Status::ok;
}

__attribute__((noinline, noclone)) void Controller::set_mode(Mode m) {
    if (m == mode_) return;
    if (m == Mode::manual) manual_ = round_q16_at(u_[0]);
    synced_ = 0;
    mode_ = m;
}

__attribute__((noinline)) void Controller::set_manual_output(int16_t m) { manual_ = clamp16(m, lo_, hi()); }

// The tracking sample of update() with zero error sets exactly this state (output manual_, both past
// outputs equal to it, no error history, no saturation): reset() runs it in manual mode instead of
// having its own copy of those stores (-40 bytes on the AVR).
void Controller::reset(int16_t u0) {
    set_manual_output(u0);
    const Mode m = mode_;
    mode_ = Mode::manual;
    synced_ = 0;
    update(0, 0);
    mode_ = m;
    synced_ = uint8_t(m);  // automatic (1): no transfer sample; manual mode (0) keeps tracking
}

// The kernel (coefficients.hpp): u(n) = a1 u(n-1) + a2 u(n-2) + b0 e(n) + b1 e(n-1) + b2 e(n-2), with
// u(n-1), u(n-2) the clamped outputs. check() guarantees a1, a2 in {-1, 0, 1} and that no partial sum
// leaves int32. The products run in a loop over b0..b2 and e(n)..e(n-2): one copy of the multiply.
// Out of line (the firmware calls it once): inside it the fields are reached through this (2-byte LDD/STD),
// not as a global's fixed addresses (4-byte LDS/STS), which saves ~150 bytes.
__attribute__((noinline, noclone)) int16_t Controller::update(int16_t w, int16_t y) {
    const int16_t e = control_error(w, y, c_.e_max);  // the clamp the headroom rule chose
    int32_t v = u_[0];
    if (!synced_) {  // manual mode, or the first automatic sample after a change
        // Tracking: the state as if the output had been v for a while with error e, so the law's next
        // step has no proportional kick (bumpless transfer).
        if (mode_ == Mode::manual) v = to_q16(manual_);
        // automatic (1): runs from the next sample; manual mode tracks every sample. The mode byte as it is
        // (Mode's values are 0 and 1: no compare)
        synced_ = uint8_t(mode_);
        u_[1] = v;
        e_[1] = e;
    } else {
        e_[0] = e;
        const int32_t* b = &c_.b0;  // b0, b1, b2 in a row (static_assert in coefficients.hpp)
        const int16_t* x = e_;
        v = 0;
        for (uint8_t i = terms_; i; --i) mac_q16(v, b, x);
        int32_t u2 = u_[1];
        asm("" : "+r"(u2));  // loaded once, before the branches (the compiler loaded it in each)
        if (c_.a2 > 0) v += u2;
        else if (c_.a2 < 0) v -= u2;
        const int32_t u1 = u_[0];
        if (c_.a1 > 0) v += u1;
        else if (c_.a1 < 0) v -= u1;
        u_[1] = u1;
    }
    e_[2] = e_[1];
    e_[1] = e;
    // The upper limit widened (to_q16: three instructions, and it is the clamped value), compared as 32
    // bits (4 B fewer than comparing the upper half of v - 1); v < L 2^16 <=> v / 2^16 < L, the upper
    // half of v being the floor.
    int8_t sat = 0;
    const int32_t top = to_q16(hi());
    if (v > top) {
        sat = 1;
        v = top;
    } else if (int16_t(v >> kFracBits) < lo_) {
        sat = -1;
        v = to_q16(lo_);
    }
    sat_ = sat;
    u_[0] = v;
    return round_q16(v);
}

}  // namespace pscontrol
