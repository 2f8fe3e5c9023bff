// The plant models against closed-form solutions (no simulator involved).
#include <gtest/gtest.h>

#include <cmath>

#include "psdesign/heater_plant.hpp"
#include "psdesign/linear_plant.hpp"
#include "psdesign/rc_plant.hpp"
#include "psdesign/sampling_design.hpp"

using namespace psdesign;

TEST(RcPlant, StepResponseIsTheExponential) {
    RcPlant rc;  // 10 kOhm, 50 uF
    rc.set_input(0.0, 5.0);
    for (double t : {0.1, 0.5, 1.0, 2.5})
        EXPECT_NEAR(rc.output(t), 5.0 * (1 - std::exp(-t / 0.5)), 1e-12) << t;
    EXPECT_DOUBLE_EQ(rc.time_constant(), 0.5);
}

TEST(RcPlant, LoadChangesGainAndTimeConstantAsComputed) {
    RcPlant rc;
    rc.set_load(0.0, true, 20e3);
    EXPECT_NEAR(rc.gain(), 2.0 / 3.0, 1e-12);           // R_L / (R + R_L)
    EXPECT_NEAR(rc.time_constant(), 1.0 / 3.0, 1e-12);  // C (R || R_L)
    rc.set_input(0.0, 3.0);
    EXPECT_NEAR(rc.output(1.0 / 3.0), 2.0 * (1 - std::exp(-1.0)), 1e-12);
    rc.set_load(1.0 / 3.0, false, 0);
    EXPECT_DOUBLE_EQ(rc.gain(), 1.0);
}

TEST(RcPlant, SquareWaveRippleEqualsTheClosedForm) {
    // Drive the RC edge by edge at 25 % duty, 131 ms period (Chamraz Fig. 9), and measure pk-pk.
    RcPlant rc;
    const double period = 1024.0 * 1024.0 / 8e6, duty = 0.25;
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 200; ++k) {
        const double t0 = k * period;
        rc.set_input(t0, 5.0);
        const double at_rise = rc.output(t0);
        rc.set_input(t0 + duty * period, 0.0);
        const double at_fall = rc.output(t0 + duty * period);
        if (k > 150) {
            lo = std::min(lo, at_rise);
            hi = std::max(hi, at_fall);
        }
    }
    EXPECT_NEAR(hi - lo, ripple_exact(5.0, duty, 0.5, period), 1e-9);
    EXPECT_NEAR(hi - lo, 0.245, 0.245 * 0.02);
}

TEST(LinearPlant, FirstOrderEqualsTheRc) {
    auto lp = LinearPlant::first_order(1.0, 0.5);
    RcPlant rc;
    for (int k = 0; k < 400; ++k) {
        const double t = k * 0.0125;
        const double u = (k / 7) % 2 ? 5.0 : 1.0;
        lp.set_input(t, u);
        rc.set_input(t, u);
        EXPECT_NEAR(lp.output(t + 0.006), rc.output(t + 0.006), 1e-9);
    }
    EXPECT_LE(lp.cached_intervals(), 8u);  // repeating intervals reuse the matrix exponential
}

TEST(LinearPlant, SecondOrderStepMatchesTheAnalyticResponse) {
    const double k = 2.0, wn = 4.0, zeta = 0.3;
    auto p = LinearPlant::second_order(k, wn, zeta);
    p.set_input(0.0, 1.0);
    const double wd = wn * std::sqrt(1 - zeta * zeta), phi = std::acos(zeta);
    for (double t : {0.1, 0.4, 0.8, 1.5, 3.0}) {
        const double y = k * (1 - std::exp(-zeta * wn * t) * std::sin(wd * t + phi) / std::sqrt(1 - zeta * zeta));
        EXPECT_NEAR(p.output(t), y, 1e-9) << t;
    }
}

TEST(LinearPlant, DeadTimeDelaysTheInputByL) {
    // Bengtsson's heating plant shape: K, L = 9 s, T = 100 s
    auto p = LinearPlant::fopdt(0.5, 9.0, 100.0);
    p.set_input(0.0, 2.0);
    EXPECT_DOUBLE_EQ(p.output(8.999), 0.0);
    for (double t : {20.0, 109.0, 300.0})
        EXPECT_NEAR(p.output(t), 1.0 * (1 - std::exp(-(t - 9.0) / 100.0)), 1e-9) << t;
    EXPECT_NEAR(p.predict(300.0), p.output(300.0), 1e-12);
}

// predict() from a state last advanced long ago (the pin at 0 % or 100 % duty has no edges): the inputs
// waiting in the dead-time line act on the way, as output() would apply them. Found by the heating
// study: at 0 % duty after 100 % the ADC saw the temperature still rising, so a bilinear PID stayed at 0 %.
TEST(LinearPlant, PredictAppliesTheDelayedInputsFallingDue) {
    auto p = LinearPlant::fopdt(0.46, 9.0, 100.0);
    p.set_input(0.0, 5.0);
    p.set_input(20.0, 0.0);  // falls due at 29 s; nothing advances the plant after this
    for (double t : {25.0, 29.0, 40.0, 200.0}) {
        auto reference = p;
        EXPECT_NEAR(p.predict(t), reference.output(t), 1e-12) << t;
    }
    // the closed form at 200 s: heated 9 s .. 29 s, then cooling
    const double peak = 0.46 * 5 * (1 - std::exp(-20.0 / 100));
    EXPECT_NEAR(p.predict(200.0), peak * std::exp(-(200.0 - 29.0) / 100), 1e-9);
}

// Issue 12 item 15: first_order(NaN, 1) was accepted and every output was NaN (pssim printed
// "nan -> 3.000", ripple "-inf mV"); NaN passes a plain "t <= 0" or "l < 0" test.
TEST(LinearPlant, FactoriesRefuseNonFiniteParameters) {
    const double nan = std::nan(""), inf = INFINITY;
    EXPECT_THROW(LinearPlant::first_order(nan, 1.0), std::invalid_argument);
    EXPECT_THROW(LinearPlant::first_order(inf, 1.0), std::invalid_argument);
    EXPECT_THROW(LinearPlant::first_order(1.0, inf), std::invalid_argument);
    EXPECT_THROW(LinearPlant::first_order(1.0, nan), std::invalid_argument);
    EXPECT_THROW(LinearPlant::fopdt(1.0, nan, 1.0), std::invalid_argument);
    EXPECT_THROW(LinearPlant::fopdt(1.0, inf, 1.0), std::invalid_argument);
    EXPECT_THROW(LinearPlant::second_order(nan, 1.0, 0.5), std::invalid_argument);
    EXPECT_THROW(LinearPlant::second_order(1.0, inf, 0.5), std::invalid_argument);
    EXPECT_THROW(LinearPlant::second_order(1.0, 1.0, nan), std::invalid_argument);
    EXPECT_NO_THROW(LinearPlant::fopdt(-1.0, 0.0, 1.0));  // a negative gain is a model; pssim's board refuses it
}

// Bengtsson 2020 section 3.1: duty 20 % -> 60 % moved the amplified LM35 from 3.03 V to 3.95 V.
TEST(HeaterPlant, PaperNumbersGiveK046AndAmbient257C) {
    using H = HeaterModel;
    EXPECT_NEAR(H::kSensorVoltsPerCelsius, 0.1, 1e-15);
    EXPECT_NEAR(H::kPaperK, 0.46, 1e-12);         // 0.92 V / 2.0 V
    EXPECT_NEAR(H::kPaperAmbientC, 25.7, 1e-12);  // (3.03 - 0.46 x 1.0) / 0.1
    const HeaterModel m;
    EXPECT_NEAR(m.celsius_per_pin_volt(), 4.6, 1e-12);
    EXPECT_NEAR(m.u_ss(30.0), 4.3 / 4.6, 1e-12);
    EXPECT_NEAR(m.highest_C(), 25.7 + 23.0, 1e-12);  // 100 % duty: 48.7 C (the paper set V_p for about 50 C)
    // the model reproduces the paper's two plateaus
    for (auto [duty, volts] : {std::pair{0.2, 3.03}, std::pair{0.6, 3.95}}) {
        HeaterPlant p;
        p.set_input(0.0, duty * 5.0);
        EXPECT_NEAR(p.output(2000.0), volts, 1e-6) << duty;
    }
}

TEST(HeaterPlant, StepIsAmbientPlusTheDelayedLag) {
    HeaterPlant p;  // K 0.46, L 9 s, T 100 s, at rest at 25.7 C
    p.set_input(0.0, 2.0);
    EXPECT_NEAR(p.output(8.99), 2.57, 1e-12);
    for (double t : {9.0, 50.0, 109.0, 400.0})
        EXPECT_NEAR(p.output(t), 2.57 + 0.92 * (1 - std::exp(-(t - 9.0) / 100.0)), 1e-9) << t;
    EXPECT_DOUBLE_EQ(p.volts_per_celsius(), 0.1);
}

TEST(HeaterPlant, StartAtRestHoldsWithUssOnThePinAndInTheDelayLine) {
    HeaterModel m;
    m.start_C = 30.0;
    HeaterPlant p(m);
    EXPECT_NEAR(p.output(0.0), 3.0, 1e-12);
    p.set_input(0.0, m.u_ss(30.0));
    for (double t : {1.0, 5.0, 9.5, 100.0, 1000.0}) EXPECT_NEAR(p.output(t), 3.0, 1e-9) << t;
    // a step of the input acts only after L: the delay line held u_ss, not 0
    HeaterPlant q(m);
    q.set_input(0.0, 0.0);
    EXPECT_NEAR(q.output(8.999), 3.0, 1e-12);
    EXPECT_LT(q.output(20.0), 3.0 - 0.01);
}

TEST(HeaterPlant, RefusesWhatItCannotBe) {
    auto with = [](auto set) {
        HeaterModel m;
        set(m);
        return m;
    };
    EXPECT_THROW(HeaterPlant{with([](HeaterModel& m) { m.K = 0; })}, std::invalid_argument);
    EXPECT_THROW(HeaterPlant{with([](HeaterModel& m) { m.L = -1; })}, std::invalid_argument);
    EXPECT_THROW(HeaterPlant{with([](HeaterModel& m) { m.T = 0; })}, std::invalid_argument);
    EXPECT_THROW(HeaterPlant{with([](HeaterModel& m) { m.start_C = 20; })}, std::invalid_argument);
    EXPECT_THROW(HeaterPlant{with([](HeaterModel& m) { m.start_C = 49; })}, std::invalid_argument);
    // both ends as written in decimal, though the paper's numbers are not exact in binary
    EXPECT_NO_THROW(HeaterPlant{with([](HeaterModel& m) { m.start_C = 48.7; })});
    EXPECT_NO_THROW(HeaterPlant{with([](HeaterModel& m) { m.start_C = 25.7; })});
    EXPECT_THROW(HeaterPlant{with([](HeaterModel& m) { m.start_C = 48.71; })}, std::invalid_argument);
}

// Bengtsson's cold spray: the output state steps at once and relaxes back with T.
TEST(HeaterPlant, PerturbStepsTheOutputAndItRecoversWithT) {
    HeaterModel m;
    m.start_C = 30.0;
    HeaterPlant p(m);
    p.set_input(0.0, m.u_ss(30.0));
    ASSERT_TRUE(p.perturb(20.0, HeaterModel::volts(-5.0)));
    EXPECT_NEAR(p.output(20.0), 2.5, 1e-12);
    for (double dt : {1.0, 100.0, 300.0}) EXPECT_NEAR(p.output(20.0 + dt), 3.0 - 0.5 * std::exp(-dt / 100.0), 1e-9) << dt;
}

TEST(LinearPlant, PerturbShiftsTheStateAlongC) {
    // second order at rest: y jumps by delta, the velocity is untouched, then the analytic free response
    auto p = LinearPlant::second_order(1.0, 4.0, 0.3);
    ASSERT_TRUE(p.perturb(1.0, 0.25));
    EXPECT_NEAR(p.output(1.0), 0.25, 1e-12);
    const double zeta = 0.3, wn = 4.0, wd = wn * std::sqrt(1 - zeta * zeta), phi = std::acos(zeta);
    for (double t : {0.2, 0.7, 2.0})
        EXPECT_NEAR(p.output(1.0 + t), 0.25 * std::exp(-zeta * wn * t) * std::sin(wd * t + phi) / std::sqrt(1 - zeta * zeta), 1e-9);
    LinearPlant zero(Eigen::MatrixXd::Constant(1, 1, -1.0), Eigen::VectorXd::Ones(1), Eigen::RowVectorXd::Zero(1));
    EXPECT_FALSE(zero.perturb(0.0, 1.0));
    // hold() needs a rest state: an integrator has none
    LinearPlant integrator(Eigen::MatrixXd::Zero(1, 1), Eigen::VectorXd::Ones(1), Eigen::RowVectorXd::Ones(1));
    EXPECT_THROW(integrator.hold(1.0), std::invalid_argument);
}

TEST(RcPlant, PerturbIsACapacitorVoltageJump) {
    RcPlant rc;
    rc.set_input(0.0, 5.0);
    const double y1 = rc.output(1.0);
    ASSERT_TRUE(rc.perturb(1.0, -1.0));
    EXPECT_NEAR(rc.output(1.0), y1 - 1.0, 1e-12);
    EXPECT_NEAR(rc.output(1.5), 5.0 + (y1 - 1.0 - 5.0) * std::exp(-1.0), 1e-12);
}
