// The five control laws as small state machines over Q16 states. A law knows nothing of modes: the
// Controller template (controller.hpp) adds manual/automatic mode, bumpless transfer and limits.
//
// Every law offers the same four operations:
//   design(params, c)  physical parameters -> coefficients (integer arithmetic, see coefficients.hpp)
//   check(c)           refuse coefficient sets that could overflow (or, recursive laws, grow)
//   step(c, e, lo, hi, sat)  one sample in automatic mode: returns the clamped output (Q16) and sets
//                      sat to +1 / -1 / 0 when the unclamped value was above / below / within the limits
//   track(c, u, e)     set the state as if the output had been u and the error e (manual mode, transfer)
//   reset(u)           steady state at output u with zero error history
#pragma once
#include <stdint.h>

#include "pscontrol/coefficients.hpp"
#include "pscontrol/fixed_point.hpp"

namespace pscontrol {

// Chamraz's PS, velocity form. The state is the clamped output itself, so the law cannot wind up:
// the stored m(n-1) never leaves [lo, hi] (the velocity form is its own anti-reset-windup).
class PsLaw {
public:
    using Coefficients = PsCoefficients;
    static Status design(const ControllerParams& p, Coefficients& c) { return design_ps(p, c); }
    static Status check(const Coefficients& c) { return check_ps(c); }
    int32_t step(const Coefficients& c, int16_t e, int32_t lo, int32_t hi, int8_t& sat);
    void track(const Coefficients&, int32_t u, int16_t e) { m_ = u; e1_ = e; }
    void reset(int32_t u) { m_ = u; e1_ = 0; }

private:
    int32_t m_ = 0;
    int16_t e1_ = 0;
};

// Bengtsson's Euler PI (eq. 8) and PID (eq. 9), positional with a running sum I = ki * sum(e).
// Anti-reset-windup is tied to the actuator: while the output is saturated the sum may move away from
// the limit freely, but towards it only as far as needed to put the output exactly on the limit.
template <bool WithDerivative>
class EulerLaw {
public:
    using Coefficients = EulerCoefficients;
    static Status design(const ControllerParams& p, Coefficients& c) {
        return design_euler(p, WithDerivative, c);
    }
    static Status check(const Coefficients& c) { return check_euler(c); }  // PI ignores kd
    int32_t step(const Coefficients& c, int16_t e, int32_t lo, int32_t hi, int8_t& sat);
    void track(const Coefficients& c, int32_t u, int16_t e) { i_ = u - c.kp * e; e1_ = e; }
    void reset(int32_t u) { i_ = u; e1_ = 0; }

private:
    int32_t i_ = 0;
    int16_t e1_ = 0;
};

// Bengtsson's bilinear PI (eq. 20) and PID (eq. 21): a recursion on past outputs. The stored past
// outputs are the clamped ones (what the actuator really did), which bounds the recursion under
// saturation and makes it its own anti-reset-windup, like the PS velocity form.
template <bool SecondOrder>
class RecursiveLaw {
public:
    using Coefficients = RecursiveCoefficients;
    static Status design(const ControllerParams& p, Coefficients& c) {
        return design_bilinear(p, SecondOrder, c);
    }
    static Status check(const Coefficients& c) {
        if (!SecondOrder && (c.a2 != 0 || c.b2 != 0)) return Status::unstable_recursion;
        return check_recursive(c);
    }
    int32_t step(const Coefficients& c, int16_t e, int32_t lo, int32_t hi, int8_t& sat);
    void track(const Coefficients&, int32_t u, int16_t e) { u1_ = u2_ = u; e1_ = e2_ = e; }
    void reset(int32_t u) { u1_ = u2_ = u; e1_ = e2_ = 0; }

private:
    int32_t u1_ = 0, u2_ = 0;
    int16_t e1_ = 0, e2_ = 0;
};

extern template class EulerLaw<false>;
extern template class EulerLaw<true>;
extern template class RecursiveLaw<false>;
extern template class RecursiveLaw<true>;

}  // namespace pscontrol
