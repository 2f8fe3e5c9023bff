// Host closed-loop reference: a discrete controller (the double reference laws) on the ideal RC plant
// dy/dt = (K u - y) / T, integrated exactly between input changes. The controller samples at n T_v and
// its output is applied eps T_v later (eps = 0: at once), as in Chamraz's Fig. 5.
#pragma once
#include <functional>
#include <vector>

#include "psdesign/step_metrics.hpp"

namespace psdesign {

enum class LawKind { ps, euler_pi, euler_pid, bilinear_pi, bilinear_pid };

struct LoopConfig {
    LawKind law = LawKind::ps;
    double kp = 1.0, ti = 0.5, td = 0.0, tv = 0.11, eps = 1.0;  // controller (s)
    double plant_k = 1.0, plant_t = 0.5;                        // RC plant
    double u_max = 5.0;                                         // actuator span 0 .. u_max (V)
    struct Step { double t, w; };
    std::vector<Step> setpoints = {{0.0, 3.0}};  // setpoint changes (V), applied at the next sample
    double duration = 5.0;                       // s
    double trace_dt = 0.001;                     // s
};

struct TracePoint {
    double t, w, y, u;
};

// One controller sample: setpoint and measured output in volts -> actuator value in volts.
using ControlLaw = std::function<double(double w, double y)>;

// With cfg's law from the double reference laws ...
std::vector<TracePoint> simulate_loop(const LoopConfig& cfg);
// ... or with any controller (e.g. the fixed-point one behind ADC/PWM quantisation).
std::vector<TracePoint> simulate_loop(const LoopConfig& cfg, const ControlLaw& law);
std::vector<Sample> output_samples(const std::vector<TracePoint>& trace);

}  // namespace psdesign
