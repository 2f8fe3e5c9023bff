// Step-response figures of a sampled trace: overshoot, 10-90 % rise time, settling into a band given as
// a fraction of the step size, steady-state error and ripple. Used by the closed-loop reference, pssim
// and the tests, so every table in docs/ is computed the same way.
#pragma once
#include <vector>

namespace psdesign {

struct Sample {
    double t;  // s
    double y;  // output, any unit
};

struct StepMetrics {
    double overshoot_pct = 0;    // beyond the target, in % of the step size (0 if none)
    double rise_s = -1;          // 10 % -> 90 % of the step; -1 if not reached
    double settling_2pct_s = -1; // from the step until y stays within 2 % of the step size; -1 never
    double settling_1pct_s = -1;
    double ss_error = 0;         // mean(y) - target over the last `tail_s` of the window
    double ripple = 0;           // max(y) - min(y) over the same tail
};

// Analyses the part of `trace` with t0 <= t < t_end; y_start is the output before the step.
StepMetrics step_metrics(const std::vector<Sample>& trace, double t0, double t_end, double y_start,
                         double target, double tail_s = 0.5);

}  // namespace psdesign
