#include "pscontrol/laws.hpp"

namespace pscontrol {
namespace {

// Clamp v to [lo, hi] and report which side it hit.
inline int32_t saturate(int32_t v, int32_t lo, int32_t hi, int8_t& sat) {
    if (v > hi) {
        sat = 1;
        return hi;
    }
    if (v < lo) {
        sat = -1;
        return lo;
    }
    sat = 0;
    return v;
}

// a * u for the small integer recursion coefficients (|a| <= 2): adds, not a 32-bit multiply.
inline int32_t times_small(int8_t a, int32_t u) {
    switch (a) {
        case 0: return 0;
        case 1: return u;
        case -1: return -u;
        case 2: return u + u;
        default: return -(u + u);
    }
}

}  // namespace

int32_t PsLaw::step(const Coefficients& c, int16_t e, int32_t lo, int32_t hi, int8_t& sat) {
    // m(n) = m(n-1) + K_R [e(n) - e(n-1)] + K_R (T_v / T_I) e(n-1)
    int32_t v = m_ + c.kp * int16_t(e - e1_) + c.ki * e1_;
    m_ = saturate(v, lo, hi, sat);
    e1_ = e;
    return m_;
}

template <bool WithDerivative>
int32_t EulerLaw<WithDerivative>::step(const Coefficients& c, int16_t e, int32_t lo, int32_t hi,
                                       int8_t& sat) {
    int32_t p = c.kp * e;
    if (WithDerivative) p += c.kd * int16_t(e - e1_);
    e1_ = e;
    int32_t candidate = i_ + c.ki * e;
    int32_t v = p + candidate;
    if (v > hi) {
        // Integrate towards the limit only until P + I sits on it; never push further.
        int32_t on_limit = hi - p;
        int32_t ceiling = i_ > on_limit ? i_ : on_limit;
        i_ = candidate < ceiling ? candidate : ceiling;
        sat = 1;
        return hi;
    }
    if (v < lo) {
        int32_t on_limit = lo - p;
        int32_t floor = i_ < on_limit ? i_ : on_limit;
        i_ = candidate > floor ? candidate : floor;
        sat = -1;
        return lo;
    }
    i_ = candidate;
    sat = 0;
    return v;
}

template <bool SecondOrder>
int32_t RecursiveLaw<SecondOrder>::step(const Coefficients& c, int16_t e, int32_t lo, int32_t hi,
                                        int8_t& sat) {
    int32_t v = times_small(c.a1, u1_) + c.b0 * e + c.b1 * e1_;
    if (SecondOrder) v += times_small(c.a2, u2_) + c.b2 * e2_;
    int32_t u = saturate(v, lo, hi, sat);
    u2_ = u1_;
    u1_ = u;
    e2_ = e1_;
    e1_ = e;
    return u;
}

template class EulerLaw<false>;
template class EulerLaw<true>;
template class RecursiveLaw<false>;
template class RecursiveLaw<true>;

}  // namespace pscontrol
