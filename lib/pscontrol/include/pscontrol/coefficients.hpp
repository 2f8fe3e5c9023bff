// Conversion of physical parameters to Q16 integer coefficients, in integer arithmetic only (the firmware
// runs this whenever a parameter changes). Each coefficient is the exact rational value rounded once to
// the nearest Q16 step: terms are formed in Q23 (each within 2^-24), summed (at most 4 half-steps of Q23
// in b1 = 2 Ki' - 2 Kd'), then rounded once to Q16, so the worst-case error of any coefficient is
// 0.5 * 2^-16 + 2 * 2^-23 = 7.87e-6 absolute (docs/controllers.md; checked against a double-precision
// reference in tests/unit/test_coefficients.cpp). The kernel's PS and Euler coefficients are exact integer
// sums of the rounded kp, ki, kd, so the law run is exactly the law with those three coefficients.
#pragma once
#include <stddef.h>
#include <stdint.h>

#include "pscontrol/fixed_point.hpp"
#include "pscontrol/params.hpp"

namespace pscontrol {

// PS, velocity form (Chamraz eq. 4 as derived from eq. 3):
//   m(n) = m(n-1) + kp * (e(n) - e(n-1)) + ki * e(n-1),   kp = K_R, ki = K_R * T_v / T_I
struct PsCoefficients {
    int32_t kp;
    int32_t ki;
};

// Euler PI / PID (Bengtsson eq. 8 and 9), positional as printed:
//   u(n) = kp * e(n) + I(n) + kd * (e(n) - e(n-1)),   I(n) = I(n-1) + ki * e(n)
//   kp = K_P, ki = K_P * T_s / T_I, kd = K_P * T_D / T_s  (kd = 0 for PI)
// and run differenced (the same outputs while unsaturated; the anti-windup is the clamped past output,
// which is the positional law with I re-set to u_clamped - P - D: see docs/controllers.md 2.2).
struct EulerCoefficients {
    int32_t kp;
    int32_t ki;
    int32_t kd;
};

// Recursive laws (Bengtsson eq. 20 and 21, and any integer recursion of that shape):
//   u(n) = a1 * u(n-1) + a2 * u(n-2) + b0 * e(n) + b1 * e(n-1) + b2 * e(n-2)
// a1, a2 are small integers (as in Bengtsson's Table 2, "integer operations only"); bilinear PI is
// a1 = 1, a2 = 0, b2 = 0; bilinear PID is a1 = 0, a2 = 1 (poles at z = +1 and z = -1).
struct RecursiveCoefficients {
    int8_t a1;
    int8_t a2;
    int32_t b0;
    int32_t b1;
    int32_t b2;
};

enum class Algorithm : uint8_t { ps = 0, euler_pi, euler_pid, bilinear_pi, bilinear_pid };
// The PID laws, euler_pid (2) and bilinear_pid (4): the even ones but the PS (a bit test and a compare on
// the AVR; a mask 0x14 >> a is a loop). design() and Controller's count of the kernel's terms.
inline bool has_derivative(Algorithm a) { return !(uint8_t(a) & 1) && uint8_t(a); }
static_assert(uint8_t(Algorithm::euler_pid) == 2 && uint8_t(Algorithm::bilinear_pid) == 4, "the even ones");

// The one form every law runs in (the controller's kernel, docs/controllers.md section 2.4):
//   u(n) = a1 u(n-1) + a2 u(n-2) + b0 e(n) + b1 e(n-1) + b2 e(n-2),   u(n-1), u(n-2) the clamped outputs
//   ps:           a1 1, b0 kp,            b1 ki - kp                    (the velocity form above)
//   euler_pi/pid: a1 1, b0 kp + ki + kd,  b1 -(kp + 2 kd),  b2 kd      (eq. 8/9 differenced)
//   bilinear_*:   the recursion's own coefficients
// The PS form is the same integer sum as m(n-1) + kp (e - e1) + ki e1, so its outputs are unchanged.
struct Coefficients {
    int32_t b0;
    int32_t b1;
    int32_t b2;
    int8_t a1;
    int8_t a2;
    // The kernel clamps the error to +-e_max counts, kSignalMax >> s for s = 0..kEShiftMax. kSignalMax (full
    // range) unless the gains are so high that a full-range error could overflow int32: design() then
    // halves the clamp until the worst case fits, and only while K_P times the clamp still drives the
    // output two full ranges past its limit (beyond the clamp the law would be saturated anyway).
    // docs/controllers.md, headroom rule. The counts, not s: the kernel needs them, and a variable shift
    // is a loop on the AVR.
    int16_t e_max;
};
// The kernel and check() walk b0..b2 and a1, a2 with one pointer each.
static_assert(offsetof(Coefficients, b1) == offsetof(Coefficients, b0) + sizeof(int32_t) &&
                  offsetof(Coefficients, b2) == offsetof(Coefficients, b1) + sizeof(int32_t) &&
                  offsetof(Coefficients, a2) == offsetof(Coefficients, a1) + 1,
              "Coefficients' layout");

constexpr uint8_t kEShiftMax = 4;  // the error clamp is at least kSignalMax / 16 = 64 counts (0.3125 V)
Status design(Algorithm a, const ControllerParams& p, Coefficients& out);
// design() without its range check, for parameters already known to be within the documented ranges
// (check_ranges(p) == ok; otherwise the result is undefined). The firmware's: its parameter set is
// range-checked wherever a value comes in (lib/psapp param_in_range, on the table of these ranges), so
// a second check would be code that never refuses anything.
Status design_in_range(Algorithm a, const ControllerParams& p, Coefficients& out);
// ok when the set has the shape of law a (see check's comment), its recursion is stable and no
// intermediate of an update can leave int32 with the error clamped to e_max (kSignalMax >> s, s at most
// kEShiftMax); otherwise the reason.
Status check(Algorithm a, const Coefficients& c);

// The laws' own coefficient names, for host tools and tests (the firmware uses Coefficients only). The
// conversions saturate to int32, so an absurd typed set is refused by check() instead of wrapping.
namespace detail {
inline int32_t sat32(int64_t v) {
    return v > 2147483647 ? int32_t(2147483647) : v < -2147483647 ? int32_t(-2147483647) : int32_t(v);
}
}  // namespace detail
inline Coefficients to_unified(const PsCoefficients& c) {
    return {c.kp, detail::sat32(int64_t(c.ki) - c.kp), 0, 1, 0, kSignalMax};
}
inline Coefficients to_unified(const EulerCoefficients& c) {
    return {detail::sat32(int64_t(c.kp) + c.ki + c.kd), detail::sat32(-int64_t(c.kp) - 2 * int64_t(c.kd)), c.kd, 1,
            0, kSignalMax};
}
inline Coefficients to_unified(const RecursiveCoefficients& c) { return {c.b0, c.b1, c.b2, c.a1, c.a2, kSignalMax}; }
inline void from_unified(const Coefficients& c, PsCoefficients& t) { t = {c.b0, c.b0 + c.b1}; }
inline void from_unified(const Coefficients& c, EulerCoefficients& t) {
    t = {-c.b1 - 2 * c.b2, c.b0 + c.b1 + c.b2, c.b2};
}
inline void from_unified(const Coefficients& c, RecursiveCoefficients& t) { t = {c.a1, c.a2, c.b0, c.b1, c.b2}; }

// Each returns ok and writes `out`, or an error and leaves `out` untouched.
Status design_ps(const ControllerParams& p, PsCoefficients& out);
Status design_euler(const ControllerParams& p, bool with_derivative, EulerCoefficients& out);
Status design_bilinear(const ControllerParams& p, bool with_derivative, RecursiveCoefficients& out);

// check() for a recursion of any shape: besides the headroom, refuses a characteristic polynomial
// z^2 - a1 z - a2 with a root outside the unit circle or a repeated root on it (the homogeneous
// solution would grow without bound).
Status check_recursive(const RecursiveCoefficients& c);

}  // namespace pscontrol
