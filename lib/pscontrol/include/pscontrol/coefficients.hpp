// Conversion of physical parameters to Q16 integer coefficients, in integer arithmetic only (the firmware
// runs this whenever a parameter changes). Each coefficient is the exact rational value rounded once to
// the nearest Q16 step: terms are formed in Q24 (each within 2^-25), summed (at most 4 half-steps of Q24
// in b1 = 2 Ki' - 2 Kd'), then rounded once to Q16, so the worst-case error of any coefficient is
// 0.5 * 2^-16 + 2 * 2^-24 = 7.75e-6 absolute (docs/controllers.md; checked against a double-precision
// reference in tests/unit/test_coefficients.cpp).
#pragma once
#include <stdint.h>

#include "pscontrol/params.hpp"

namespace pscontrol {

// PS, velocity form (Chamraz eq. 4 as derived from eq. 3):
//   m(n) = m(n-1) + kp * (e(n) - e(n-1)) + ki * e(n-1),   kp = K_R, ki = K_R * T_v / T_I
struct PsCoefficients {
    int32_t kp;
    int32_t ki;
};

// Euler PI / PID, positional (Bengtsson eq. 8 and 9):
//   u(n) = kp * e(n) + I(n) + kd * (e(n) - e(n-1)),   I(n) = I(n-1) + ki * e(n)
//   kp = K_P, ki = K_P * T_s / T_I, kd = K_P * T_D / T_s  (kd = 0 for PI)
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
constexpr uint8_t kAlgorithmCount = 5;

// All five laws in one shape, so that one controller object can switch between them at run time:
//   ps:         k0 = kp, k1 = ki
//   euler_*:    k0 = kp, k1 = ki, k2 = kd (0 for PI)
//   bilinear_*: k0..k2 = b0..b2, a1, a2
struct Coefficients {
    int32_t k0;
    int32_t k1;
    int32_t k2;
    int8_t a1;
    int8_t a2;
};

Status design(Algorithm a, const ControllerParams& p, Coefficients& out);
Status check(Algorithm a, const Coefficients& c);

inline Coefficients to_unified(const PsCoefficients& c) { return {c.kp, c.ki, 0, 0, 0}; }
inline Coefficients to_unified(const EulerCoefficients& c) { return {c.kp, c.ki, c.kd, 0, 0}; }
inline Coefficients to_unified(const RecursiveCoefficients& c) { return {c.b0, c.b1, c.b2, c.a1, c.a2}; }
inline void from_unified(const Coefficients& c, PsCoefficients& t) { t = {c.k0, c.k1}; }
inline void from_unified(const Coefficients& c, EulerCoefficients& t) { t = {c.k0, c.k1, c.k2}; }
inline void from_unified(const Coefficients& c, RecursiveCoefficients& t) { t = {c.a1, c.a2, c.k0, c.k1, c.k2}; }

// Each returns ok and writes `out`, or an error and leaves `out` untouched.
Status design_ps(const ControllerParams& p, PsCoefficients& out);
Status design_euler(const ControllerParams& p, bool with_derivative, EulerCoefficients& out);
Status design_bilinear(const ControllerParams& p, bool with_derivative, RecursiveCoefficients& out);

// Fixed-point headroom: ok when no intermediate of the law's update can leave int32 for any error in
// +-kSignalMax and any output limits within +-kSignalMax.
Status check_ps(const PsCoefficients& c);
Status check_euler(const EulerCoefficients& c);
// Also refuses recursions whose characteristic polynomial z^2 - a1 z - a2 has a root outside the unit
// circle or a repeated root on it (the homogeneous solution would grow without bound).
Status check_recursive(const RecursiveCoefficients& c);

}  // namespace pscontrol
