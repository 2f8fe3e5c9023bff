#include "psdesign/ziegler_nichols.hpp"

#include <stdexcept>

namespace psdesign {

double step_gain(double y0, double y_inf, double u0, double u_inf) {
    if (u_inf == u0) throw std::invalid_argument("step_gain: the input step is zero");
    return (y_inf - y0) / (u_inf - u0);
}

static void require_positive(double k, double l, double t) {
    if (!(k > 0) || !(l > 0) || !(t > 0))
        throw std::invalid_argument("Ziegler-Nichols needs K > 0, L > 0 and T > 0");
}

PidTuning zn_pi(double k, double l, double t) {
    require_positive(k, l, t);
    return {0.9 * t / (k * l), 3.0 * l, 0.0};
}

PidTuning zn_pid(double k, double l, double t) {
    require_positive(k, l, t);
    return {1.2 * t / (k * l), 2.0 * l, 0.5 * l};
}

EulerPiCoefficients euler_pi(const PidTuning& p, double ts) { return {p.kp, p.kp * ts / p.ti}; }

EulerPidCoefficients euler_pid(const PidTuning& p, double ts) {
    return {p.kp, p.kp * ts / p.ti, p.kp * p.td / ts};
}

BilinearPiCoefficients bilinear_pi(const PidTuning& p, double ts) {
    const double g = p.kp / (2.0 * p.ti);
    return {g * (2.0 * p.ti + ts), -g * (2.0 * p.ti - ts)};
}

BilinearPidCoefficients bilinear_pid(const PidTuning& p, double ts) {
    const double g = p.kp / (2.0 * p.ti * ts);
    const double ti = p.ti, td = p.td;
    return {g * (2.0 * ti * ts + ts * ts + 4.0 * ti * td), g * (2.0 * ts * ts - 8.0 * ti * td),
            g * (4.0 * ti * td + ts * ts - 2.0 * ti * ts)};
}

}  // namespace psdesign
