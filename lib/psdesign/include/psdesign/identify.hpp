// Plant identification from a recorded open-loop step (the experiment of both papers): a least-squares fit
// of a first-order model K/(T s + 1) or a first-order-plus-dead-time model K e^(-L s)/(T s + 1), with
// Eigen's Levenberg-Marquardt. SI units (s, V).
#pragma once
#include <string>
#include <vector>

namespace psdesign {

struct StepRecord {
    std::vector<double> t, u, y;  // the input in effect at t, the measured output
};

enum class ModelKind { first_order, fopdt };

struct StepFit {
    ModelKind model = ModelKind::first_order;
    double k = 0, t = 0, l = 0;  // gain, time constant [s], dead time [s] (0 for first_order)
    double y0 = 0;               // output before the step
    double t_step = 0;           // when the input stepped [s]
    double u0 = 0, u1 = 0;       // the input before and after
    double rms_residual = 0;     // of the fit [units of y]
    double fit_pct = 0;          // 100 (1 - |y - y_model| / |y - mean y|): 100 = perfect (as MATLAB's compare)
    int samples = 0;
};

// Finds the single step in u (throws std::invalid_argument with a reason when there is none, or more
// than one, or the record is too short) and fits the model to y from the step on, y0 from before it.
StepFit fit_step(const StepRecord& r, ModelKind model);

// The model's response at time t for a fit.
double model_response(const StepFit& f, double t);

}  // namespace psdesign
