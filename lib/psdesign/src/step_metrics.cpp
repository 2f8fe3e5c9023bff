#include "psdesign/step_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace psdesign {

namespace {
double settling_time(const std::vector<Sample>& w, double t0, double target, double band) {
    double last_outside = -1;
    for (const Sample& s : w)
        if (std::fabs(s.y - target) > band) last_outside = s.t;
    if (last_outside < 0) return 0.0;
    if (last_outside >= w.back().t) return -1.0;  // still outside at the end of the window
    return last_outside - t0;
}
}  // namespace

StepMetrics step_metrics(const std::vector<Sample>& trace, double t0, double t_end, double y_start,
                         double target, double tail_s) {
    std::vector<Sample> w;
    for (const Sample& s : trace)
        if (s.t >= t0 && s.t < t_end) w.push_back(s);
    StepMetrics m;
    if (w.empty()) return m;
    const double step = target - y_start;
    const double dir = step >= 0 ? 1.0 : -1.0;
    const double size = std::fabs(step);
    if (size > 0) {
        double peak = -std::numeric_limits<double>::infinity();
        for (const Sample& s : w) peak = std::max(peak, dir * (s.y - target));
        m.overshoot_pct = std::max(0.0, peak / size * 100.0);
        double t10 = -1, t90 = -1;
        for (const Sample& s : w) {
            const double frac = dir * (s.y - y_start) / size;
            if (t10 < 0 && frac >= 0.1) t10 = s.t;
            if (t90 < 0 && frac >= 0.9) {
                t90 = s.t;
                break;
            }
        }
        m.rise_s = (t10 >= 0 && t90 >= 0) ? t90 - t10 : -1;
        m.settling_2pct_s = settling_time(w, t0, target, 0.02 * size);
        m.settling_1pct_s = settling_time(w, t0, target, 0.01 * size);
    }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
    int n = 0;
    for (const Sample& s : w) {
        if (s.t < w.back().t - tail_s) continue;
        lo = std::min(lo, s.y);
        hi = std::max(hi, s.y);
        sum += s.y;
        ++n;
    }
    m.ss_error = sum / n - target;
    m.ripple = hi - lo;
    return m;
}

}  // namespace psdesign
