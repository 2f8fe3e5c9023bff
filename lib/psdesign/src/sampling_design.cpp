#include "psdesign/sampling_design.hpp"

#include <cmath>
#include <stdexcept>

namespace psdesign {

double tv_shannon(double t) { return M_PI * t; }
double tv_empirical_min(double t) { return t / 10.0; }
double tv_empirical_max(double t) { return t / 6.0; }
double tv_amplitude(double t, int adc_bits) { return t / std::ldexp(1.0, adc_bits); }
double tv_dynamics(double tw) { return 0.22 * tw; }

double t_reg_paper(double tw, double tv, double eps) {
    // The paper gives the two end points; in between we interpolate linearly in eps (documented).
    return eps * (2.84 * tw + tv) + (1.0 - eps) * 5.0 * tw;
}

double pwm_period_for_suppression(double t, double factor) { return 2.0 * M_PI * t / factor; }

double ripple_paper(double v_max, double m, double t, double t_op) {
    return 2.0 * (v_max - m) / (4.0 * t / t_op - 1.0);
}

double pwm_period_for_deviation_paper(double v_max, double m, double t, double deviation) {
    return 2.0 * t * 2.0 * deviation / (v_max - m + deviation);
}

double ripple_exact(double v_max, double duty, double t, double t_op) {
    if (!(t > 0) || !(t_op > 0) || duty < 0 || duty > 1)
        throw std::invalid_argument("ripple_exact: need t > 0, t_op > 0, 0 <= duty <= 1");
    const double x = t_op / t;
    // expm1 keeps precision when t_op << t
    return v_max * std::expm1(-duty * x) * std::expm1(-(1.0 - duty) * x) / -std::expm1(-x);
}

double pwm_period_for_ripple_exact(double v_max, double duty, double t, double ripple) {
    double lo = 0.0, hi = t;
    while (ripple_exact(v_max, duty, t, hi) < ripple) hi *= 2.0;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
        const double mid = 0.5 * (lo + hi);
        (ripple_exact(v_max, duty, t, mid) <= ripple ? lo : hi) = mid;
    }
    return lo;
}

}  // namespace psdesign
