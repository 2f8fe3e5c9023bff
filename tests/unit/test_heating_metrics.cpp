// The heating study's figures (tools/psstudy/src/heating_metrics.*) on traces with closed-form answers.
#include <gtest/gtest.h>

#include <cmath>

#include "heating_metrics.hpp"
#include "report.hpp"

using namespace psstudy;

namespace {

constexpr double kDt = 0.5, kEvent = 60, kLength = 1020;

// y(t) before the event at `before`, after it f(t - event); m steps once by `m_step` at the event.
template <class F>
std::vector<TraceSample> trace(double before, F f, double m_step = 0) {
    std::vector<TraceSample> v;
    for (double t = 0; t <= kEvent + kLength + 1e-9; t += kDt)
        v.push_back({t, t < kEvent ? before : f(t - kEvent), t < kEvent ? 1.0 : 1.0 + m_step});
    return v;
}

}  // namespace

TEST(HeatingMetrics, FirstOrderStepHasItsClosedFormFigures) {
    const double tau = 100;
    const auto tr = trace(30, [&](double t) { return 40 - 10 * std::exp(-t / tau); }, 1.5);
    const TestFigures f = test_figures(tr, {TestKind::step_up, kEvent, kLength, 30, 40, 0});
    EXPECT_DOUBLE_EQ(f.overshoot_C, 0);
    EXPECT_NEAR(f.rise_s, tau * std::log(9.0), kDt);        // 10 % -> 90 %
    EXPECT_NEAR(f.settle_s, tau * std::log(10 / 0.5), kDt);  // the last time outside +-0.5 C
    EXPECT_NEAR(f.iae_Cs, 10 * tau * (1 - std::exp(-kLength / tau)), 10 * kDt);
    // the tail of the exponential over the last 5 minutes
    EXPECT_NEAR(f.osc_C, 5 * (std::exp(-720 / tau) - std::exp(-kLength / tau)), 1e-4);
    EXPECT_NEAR(f.mean_tail_C, 40, 0.005);
    EXPECT_NEAR(f.travel_pct, 1.5 * 20, 1e-9);  // 1.5 V of output = 30 % duty
}

TEST(HeatingMetrics, DownStepOvershootIsBelowTheSetValue) {
    const auto tr = trace(40, [](double t) { return 30 - 1.2 * std::exp(-t / 50) * std::sin(t / 30) + 0 * t; });
    const TestFigures f = test_figures(tr, {TestKind::step_down, kEvent, kLength, 40, 30, 0});
    EXPECT_NEAR(f.overshoot_C, 1.2 * std::exp(-30 * (M_PI / 2 - 0.5) / 50) * 0.9, 0.3);  // the first trough
    EXPECT_GT(f.overshoot_C, 0.3);
}

TEST(HeatingMetrics, SteadyOscillationAndItsGrowth) {
    // a sine of 1 C amplitude, growing by 20 % between the two last 5-minute windows
    const auto tr = trace(30, [](double t) { return 40 + (t < 420 ? 0.0 : t < 720 ? 1.0 : 1.2) * std::sin(t / 20); });
    const TestFigures f = test_figures(tr, {TestKind::step_up, kEvent, kLength, 30, 40, 0});
    EXPECT_NEAR(f.osc_C, 1.2, 0.01);
    EXPECT_NEAR(f.osc_before_C, 1.0, 0.01);
    EXPECT_NEAR(f.mean_tail_C, 40, 0.1);  // 300 s is not a whole number of periods
    EXPECT_DOUBLE_EQ(f.settle_s, -1);  // never within +-0.5 C for good
}

TEST(HeatingMetrics, CoolingRecoveryFromTheDip) {
    // 5 C down at once, back with tau 50 s and a 0.4 C overshoot bump after it
    const auto tr = trace(40, [](double t) {
        return 40 - 5 * std::exp(-t / 50) + 0.4 * std::exp(-std::pow((t - 300) / 60, 2));
    });
    const TestFigures f = test_figures(tr, {TestKind::cooling, kEvent, kLength, 40, 40, 5});
    EXPECT_NEAR(f.rise_s, 50 * std::log(10.0), 2 * kDt);  // 90 % of the dip back
    EXPECT_NEAR(f.overshoot_C, 0.4 - 5 * std::exp(-300.0 / 50), 0.01);
    EXPECT_NEAR(f.iae_Cs, 5 * 50, 60);  // the dip's area, less the bump's
}

TEST(HeatingMetrics, SettledMeansSteadyNearTheSetValueWithTheOutputActing) {
    auto outcome = [](double y_end, double m_end) {
        Outcome o;
        o.run.test = {"up", {TestKind::step_up, kEvent, kLength, 30, 40, 0}};
        o.trace = trace(30, [&](double t) { return t < 200 ? 35.0 : y_end; }, 0);
        for (auto& s : o.trace) s.m_V = s.t_s > 700 ? m_end + (m_end > 0 && m_end < 5 ? 0.01 * std::sin(s.t_s) : 0) : 2.0;
        o.completed = true;
        o.figures = test_figures(o.trace, o.run.test.window);
        return o;
    };
    EXPECT_TRUE(settled(outcome(40.2, 3.1)));    // near w, output acting
    EXPECT_FALSE(settled(outcome(36.5, 3.1)));   // 3.5 C off
    EXPECT_FALSE(settled(outcome(39.5, 0.0)));   // the output stuck at 0 %
    EXPECT_FALSE(settled(outcome(39.5, 5.0)));   // ... or at 100 %
}
