// Chamraz & Balogh's sampling-period (3.3) and PWM-period (3.5) numbers, and the exact PWM ripple
// checked against a brute-force simulation of the RC.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "psdesign/sampling_design.hpp"

using namespace psdesign;

namespace {
constexpr double kT = 0.5;      // R = 10 kOhm, C = 50 uF
constexpr double kVref = 5.0;
constexpr double kLsb = 5.0 / 1024.0;

// Independent check of ripple_exact: run the RC through many PWM periods, piecewise exponentials.
double simulated_ripple(double v, double duty, double t, double top) {
    double y = v * duty, lo = 1e9, hi = -1e9;
    for (int period = 0; period < 20000; ++period) {
        y = v + (y - v) * std::exp(-duty * top / t);  // high phase
        if (period > 19990) hi = std::max(hi, y);
        y = y * std::exp(-(1 - duty) * top / t);      // low phase
        if (period > 19990) lo = std::min(lo, y);
    }
    return hi - lo;
}
}  // namespace

TEST(ChamrazSampling, RuleAShannonGives1_57s) { EXPECT_NEAR(tv_shannon(kT), 1.57, 0.005); }

TEST(ChamrazSampling, RuleBEmpiricalGives0_05s) {
    EXPECT_DOUBLE_EQ(tv_empirical_min(kT), 0.05);
    EXPECT_NEAR(tv_empirical_max(kT), 0.0833, 0.0001);
}

TEST(ChamrazSampling, RuleDAmplitudeGivesHalfAMillisecond) {
    // The paper rounds the LSB to 5 mV and gets 0.5 ms; with the exact 5/1024 V it is 0.488 ms.
    EXPECT_NEAR(tv_amplitude(kT, 10), 0.5e-3, 0.5e-3 * 0.03);
    EXPECT_NEAR(tv_amplitude(kT, 10), kT * kLsb / kVref, 1e-12);
}

TEST(ChamrazSampling, RuleEDynamicsGives0_11s) {
    EXPECT_NEAR(tv_dynamics(kT), 0.11, 1e-12);
    EXPECT_NEAR(t_reg_paper(kT, 0.11, 1.0), 2.84 * 0.5 + 0.11, 1e-12);
    EXPECT_NEAR(t_reg_paper(kT, 0.11, 0.0), 2.5, 1e-12);
}

TEST(ChamrazPwm, SuppressionPeriods) {
    EXPECT_NEAR(pwm_period_for_suppression(kT, 10), 0.31, 0.31 * 0.02);     // omega_OP = 20 rad/s
    EXPECT_NEAR(pwm_period_for_suppression(kT, 100), 0.0314, 0.0314 * 0.005);  // "= 30 ms"
}

TEST(ChamrazPwm, RippleAt30msIsAbout77mV) {
    EXPECT_NEAR(ripple_paper(kVref, 2.5, kT, 0.030), 0.077, 0.077 * 0.02);
    // The exact value (the paper's lines are a linearisation): 5 V tanh(T_OP / 4T) = 75.0 mV.
    EXPECT_NEAR(ripple_exact(kVref, 0.5, kT, 0.030), 5.0 * std::tanh(0.030 / (4 * kT)), 1e-12);
    EXPECT_NEAR(ripple_exact(kVref, 0.5, kT, 0.030), 0.077, 0.077 * 0.03);
}

TEST(ChamrazPwm, PeriodForHalfLsbDeviationIsAbout2ms) {
    EXPECT_NEAR(pwm_period_for_deviation_paper(kVref, 2.5, kT, kLsb / 2), 2e-3, 2e-3 * 0.03);
}

TEST(ChamrazPwm, Figure9RippleIs245mV) {
    // Timer1 fast PWM 10-bit, prescaler 1024, OCR1A = 255 at 8 MHz: period 1024*1024/8 MHz = 131 ms,
    // high for 256 counts = 32.8 ms. The paper measured 240 mV.
    const double top = 1024.0 * 1024.0 / 8e6, duty = 256.0 / 1024.0;
    EXPECT_NEAR(top, 0.131, 0.001);
    const double r = ripple_exact(kVref, duty, kT, top);
    EXPECT_NEAR(r, 0.245, 0.245 * 0.01);
    EXPECT_NEAR(r, 0.240, 0.240 * 0.03);
}

TEST(ExactRipple, AgreesWithBruteForceSimulation) {
    for (double duty : {0.1, 0.25, 0.5, 0.9})
        for (double top : {1.024e-3, 0.03, 0.131})
            EXPECT_NEAR(ripple_exact(kVref, duty, kT, top), simulated_ripple(kVref, duty, kT, top), 1e-9)
                << duty << " " << top;
}

TEST(ExactRipple, FirmwarePwmPeriodIsBelowOneLsb) {
    // The firmware's Timer1 fast PWM 10-bit with prescaler 8: 1.024 ms, worst ripple at 50 %.
    EXPECT_LT(ripple_exact(kVref, 0.5, kT, 1.024e-3), 2.6e-3);
    const double top = pwm_period_for_ripple_exact(kVref, 0.5, kT, kLsb);
    EXPECT_NEAR(ripple_exact(kVref, 0.5, kT, top), kLsb, 1e-12);
    EXPECT_GT(top, 1.024e-3);
}
