#include "psdesign/reference_laws.hpp"

#include <algorithm>

namespace psdesign {

PsRef ps_coefficients(double kp, double ti, double ts) { return {kp, ti > 0 ? kp * ts / ti : 0.0}; }

EulerRef euler_coefficients(double kp, double ti, double td, double ts, bool with_derivative) {
    return {kp, ti > 0 ? kp * ts / ti : 0.0, with_derivative ? kp * td / ts : 0.0};
}

RecursiveRef bilinear_coefficients(double kp, double ti, double td, double ts, bool with_derivative) {
    const double ki = ti > 0 ? kp * ts / (2.0 * ti) : 0.0;  // Ki' of eq. 20/21
    if (!with_derivative) return {1, 0, kp + ki, -kp + ki, 0.0};
    const double kd = 2.0 * kp * td / ts;                  // Kd' of eq. 21
    return {0, 1, kp + ki + kd, 2.0 * ki - 2.0 * kd, -kp + ki + kd};
}

double RefPs::step(double e) {
    m_ = m_ + c_.kp * (e - e1_) + c_.ki * e1_;
    e1_ = e;
    if (arw_) m_ = clamp(m_);
    return clamp(m_);
}

double RefEuler::step(double e) {
    const double p = c_.kp * e + c_.kd * (e - e1_);
    e1_ = e;
    const double candidate = i_ + c_.ki * e;
    const double v = p + candidate;
    if (!arw_) {
        i_ = candidate;
        return std::clamp(v, l_.lo, l_.hi);
    }
    // back-calculation onto the limit: the sum is re-set so that P + D + I is the actuator's output
    const double u = std::clamp(v, l_.lo, l_.hi);
    i_ = u == v ? candidate : u - p;
    return u;
}

double RefRecursive::step(double e) {
    const double v = c_.a1 * u1_ + c_.a2 * u2_ + c_.b0 * e + c_.b1 * e1_ + c_.b2 * e2_;
    const double u = std::clamp(v, l_.lo, l_.hi);
    u2_ = u1_;
    u1_ = arw_ ? u : v;
    e2_ = e1_;
    e1_ = e;
    return u;
}

}  // namespace psdesign
