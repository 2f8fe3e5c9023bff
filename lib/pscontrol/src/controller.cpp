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
    s_ = is_euler(alg_) ? out_ - c_.k0 * e : out_;
    e1_ = e2_ = e;
}

int32_t Controller::step(int16_t e) {
    const Coefficients& c = c_;
    int32_t v;
    if (alg_ == Algorithm::ps) {
        v = out_ + c.k0 * int16_t(e - e1_) + c.k1 * e1_;
    } else if (is_euler(alg_)) {
        int32_t p = c.k0 * e;
        if (c.k2) p += c.k2 * int16_t(e - e1_);
        int32_t candidate = s_ + c.k1 * e;
        v = p + candidate;
        if (v > hi_) {
            int32_t on_limit = hi_ - p;  // integrate towards the limit only until P + I sits on it
            int32_t ceiling = s_ > on_limit ? s_ : on_limit;
            s_ = candidate < ceiling ? candidate : ceiling;
        } else if (v < lo_) {
            int32_t on_limit = lo_ - p;
            int32_t floor = s_ < on_limit ? s_ : on_limit;
            s_ = candidate > floor ? candidate : floor;
        } else {
            s_ = candidate;
        }
    } else {
        v = times_small(c.a1, out_) + c.k0 * e + c.k1 * e1_;
        if (c.a2) v += times_small(c.a2, s_);
        if (c.k2) v += c.k2 * e2_;
        s_ = out_;  // u(n-2) <- u(n-1)
    }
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
        const int32_t v = step(e);
        sat_ = v > hi_ ? 1 : (v < lo_ ? -1 : 0);
        out_ = clamp32(v, lo_, hi_);
    }
    return round_q16(out_);
}

}  // namespace pscontrol
