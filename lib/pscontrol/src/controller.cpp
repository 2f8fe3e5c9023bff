#include "pscontrol/controller.hpp"

namespace pscontrol {
namespace {

// a * u for the small integer recursion coefficients (|a| <= 2): adds, not a 32-bit multiply.
inline int32_t times_small(int8_t a, int32_t u) {
    if (a == 0) return 0;
    int32_t v = (a & 1) ? u : u + u;
    return a < 0 ? -v : v;
}

bool is_euler(Algorithm a) { return a == Algorithm::euler_pi || a == Algorithm::euler_pid; }

}  // namespace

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
    manual_ = clamp16(manual_, lo, hi);
    transfer_ = true;
    return Status::ok;
}

void Controller::set_mode(Mode m) {
    if (m == mode_) return;
    if (m == Mode::manual) manual_ = round_q16(out_);
    transfer_ = true;
    mode_ = m;
}

void Controller::set_manual_output(int16_t m) { manual_ = clamp16(m, round_q16(lo_), round_q16(hi_)); }

void Controller::reset(int16_t u0) {
    out_ = clamp32(to_q16(clamp16(u0, int16_t(-kSignalMax), kSignalMax)), lo_, hi_);
    manual_ = round_q16(out_);
    s_ = out_;  // I = u0 (euler) or u(n-2) = u0 (recursive)
    e1_ = e2_ = 0;
    transfer_ = false;
    sat_ = 0;
}

// The state as if the output had been out_ for a while with error e: no proportional kick follows.
void Controller::track(int16_t e) {
    s_ = is_euler(alg_) ? out_ - mul_q16(c_.k0, e) : out_;
    e1_ = e2_ = e;
}

// One function per law keeps each one's live values in registers (a combined function spills).
int32_t Controller::step_ps(int16_t e) {
    // m(n) = m(n-1) + K_R [e(n) - e(n-1)] + K_R (T_v / T_I) e(n-1)
    const int16_t e1 = e1_;
    e2_ = e1;
    e1_ = e;
    return out_ + mul_q16(c_.k0, int16_t(e - e1)) + mul_q16(c_.k1, e1);
}

int32_t Controller::step_euler(int16_t e) {
    int32_t p = mul_q16(c_.k0, e);
    if (c_.k2) p += mul_q16(c_.k2, int16_t(e - e1_));
    e2_ = e1_;
    e1_ = e;
    const int32_t i = s_;
    const int32_t candidate = i + mul_q16(c_.k1, e);
    const int32_t v = p + candidate;
    if (v > hi_) {
        const int32_t on_limit = hi_ - p;  // integrate towards the limit only until P + I sits on it
        const int32_t ceiling = i > on_limit ? i : on_limit;
        s_ = candidate < ceiling ? candidate : ceiling;
    } else if (v < lo_) {
        const int32_t on_limit = lo_ - p;
        const int32_t floor = i < on_limit ? i : on_limit;
        s_ = candidate > floor ? candidate : floor;
    } else {
        s_ = candidate;
    }
    return v;
}

int32_t Controller::step_recursive(int16_t e) {
    const int32_t u1 = out_;
    int32_t v = times_small(c_.a1, u1) + mul_q16(c_.k0, e) + mul_q16(c_.k1, e1_);
    if (c_.a2) v += times_small(c_.a2, s_);
    if (c_.k2) v += mul_q16(c_.k2, e2_);
    s_ = u1;  // u(n-2) <- u(n-1)
    e2_ = e1_;
    e1_ = e;
    return v;
}

int16_t Controller::update(int16_t w, int16_t y) {
    const int16_t e = control_error(w, y);
    if (mode_ == Mode::manual || transfer_) {
        if (mode_ == Mode::manual) out_ = to_q16(manual_);
        transfer_ = false;
        sat_ = 0;
        track(e);
    } else {
        const int32_t v = alg_ == Algorithm::ps ? step_ps(e) : is_euler(alg_) ? step_euler(e) : step_recursive(e);
        if (v > hi_) {
            sat_ = 1;
            out_ = hi_;
        } else if (v < lo_) {
            sat_ = -1;
            out_ = lo_;
        } else {
            sat_ = 0;
            out_ = v;
        }
    }
    return round_q16(out_);
}

}  // namespace pscontrol
