#include "pscontrol/controller.hpp"

namespace pscontrol {

Status Controller::configure(Algorithm a, const ControllerParams& p) {
    Coefficients c;
    Status s = design(a, p, c);
    if (s != Status::ok) return s;
    c_ = c;
    alg_ = a;
    transfer_ = true;  // a parameter or algorithm change is bumpless as well
    return s;
}

Status Controller::set_coefficients(Algorithm a, const Coefficients& c) {
    Status s = check(a, c);
    if (s != Status::ok) return s;
    c_ = c;
    alg_ = a;
    transfer_ = true;
    return s;
}

Status Controller::set_limits(int16_t lo, int16_t hi) {
    if (lo > hi || lo < -kSignalMax || hi > kSignalMax) return Status::limits_invalid;
    lo_ = to_q16(lo);
    hi_ = to_q16(hi);
    out_ = clamp32(out_, lo_, hi_);
    set_manual_output(manual_);
    transfer_ = true;
    return Status::ok;
}

void Controller::set_mode(Mode m) {
    if (m == mode_) return;
    if (m == Mode::manual) manual_ = round_q16(out_);
    transfer_ = true;
    mode_ = m;
}

// lo_, hi_ are whole counts in Q16: the upper half is the count.
void Controller::set_manual_output(int16_t m) {
    manual_ = clamp16(m, int16_t(lo_ >> kFracBits), int16_t(hi_ >> kFracBits));
}

void Controller::reset(int16_t u0) {
    set_manual_output(u0);
    out_ = to_q16(manual_);
    u2_ = out_;
    e1_ = e2_ = 0;
    transfer_ = false;
    sat_ = 0;
}

// The kernel (coefficients.hpp): u(n) = a1 u(n-1) + a2 u(n-2) + b0 e(n) + b1 e(n-1) + b2 e(n-2), with
// u(n-1), u(n-2) the clamped outputs. check() guarantees a1, a2 in {-1, 0, 1} and that no partial sum
// leaves int32.
int16_t Controller::update(int16_t w, int16_t y) {
    const int16_t e = control_error(w, y);
    int32_t v = out_;
    if (mode_ == Mode::manual || transfer_) {
        // Tracking: the state as if the output had been v for a while with error e, so the law's next
        // step has no proportional kick (bumpless transfer).
        if (mode_ == Mode::manual) v = to_q16(manual_);
        transfer_ = false;
        u2_ = v;
        e1_ = e;
    } else {
        const int32_t u1 = v;
        v = mul_q16(c_.b0, e) + mul_q16(c_.b1, e1_);
        if (c_.b2) v += mul_q16(c_.b2, e2_);  // PID laws only
        if (c_.a1) v += c_.a1 > 0 ? u1 : -u1;
        if (c_.a2) v += c_.a2 > 0 ? u2_ : -u2_;
        u2_ = u1;
    }
    e2_ = e1_;
    e1_ = e;
    int8_t sat = 0;
    if (v > hi_) {
        sat = 1;
        v = hi_;
    } else if (v < lo_) {
        sat = -1;
        v = lo_;
    }
    sat_ = sat;
    out_ = v;
    return round_q16(v);
}

}  // namespace pscontrol
