// Identification of K, T (and L) from a step: records made by psdesign's exactly integrated plants (an
// independent state-space model, not the formula the fit uses), sampled and quantised like the board's ADC.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "psdesign/identify.hpp"
#include "psdesign/linear_plant.hpp"
#include "psdesign/rc_plant.hpp"

using namespace psdesign;

namespace {

// A step u0 -> u1 at t_step, sampled every ts for `duration`, y quantised to 5 V / 1024 plus noise.
StepRecord record(Plant& p, double u0, double u1, double t_step, double ts, double duration, double noise_V) {
    std::mt19937 rng(7);
    std::normal_distribution<double> n(0, noise_V);
    StepRecord r;
    // settled at u0 first: the record starts 20 time constants of the slowest plant later
    const double settle = 2000.0;
    p.set_input(0, u0);
    bool stepped = false;
    for (int i = 0; i * ts < duration; ++i) {
        const double t = i * ts;
        if (!stepped && t >= t_step) p.set_input(settle + t, u1), stepped = true;
        const double y = p.output(settle + t) + (noise_V > 0 ? n(rng) : 0.0);
        r.t.push_back(t);
        r.u.push_back(stepped ? u1 : u0);
        r.y.push_back(std::round(y / (5.0 / 1024)) * (5.0 / 1024));
    }
    return r;
}

}  // namespace

TEST(Identify, FirstOrderFitOfTheRcCircuitFromBoardLikeSamples) {
    RcPlant rc;  // R = 10 kOhm, C = 50 uF: K = 1, T = 0.5 s
    const auto r = record(rc, 0.0, 2.5, 0.55, 0.11, 4.0, 0.003);
    const StepFit f = fit_step(r, ModelKind::first_order);
    EXPECT_NEAR(f.k, 1.0, 0.01);
    EXPECT_NEAR(f.t, 0.5, 0.01);
    EXPECT_EQ(f.l, 0.0);
    EXPECT_GT(f.fit_pct, 95.0);
}

TEST(Identify, FopdtFitOfBengtssonsHeatingPlant) {
    // the shape of Bengtsson's heating plant (L = 9 s, T = 100 s), in volts, sampled every second
    LinearPlant p = LinearPlant::fopdt(0.8, 9.0, 100.0);
    const auto r = record(p, 0.5, 4.5, 20.0, 1.0, 600.0, 0.002);
    const StepFit f = fit_step(r, ModelKind::fopdt);
    EXPECT_NEAR(f.k, 0.8, 0.8 * 0.02);
    EXPECT_NEAR(f.l, 9.0, 9.0 * 0.05);
    EXPECT_NEAR(f.t, 100.0, 100.0 * 0.03);
    // the first-order model cannot explain the dead time: a visibly worse fit
    const StepFit g = fit_step(r, ModelKind::first_order);
    EXPECT_GT(g.rms_residual, 2 * f.rms_residual);
}

TEST(Identify, RefusesARecordWithoutASingleStep) {
    StepRecord r;
    for (int i = 0; i < 20; ++i) r.t.push_back(i), r.u.push_back(1.0), r.y.push_back(0.0);
    EXPECT_THROW(fit_step(r, ModelKind::first_order), std::invalid_argument);
    r.u[5] = 2.0;  // up and down again
    EXPECT_THROW(fit_step(r, ModelKind::first_order), std::invalid_argument);
}
