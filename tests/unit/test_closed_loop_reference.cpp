// The host closed-loop reference: PS on the ideal RC (T = 0.5 s), K_R = 1, T_I = 0.5 s, T_v = 0.11 s.
//  1. The event-driven simulator equals an independent difference equation at the sampling instants.
//  2. Overshoot and settling against Chamraz's prediction (t_reg ~ 2.84 T_w + eps T_v with < 1 %
//     overshoot for eps = 1; ~ 5 T_w for eps = 0); docs/controllers.md explains the differences.
//  3. The fixed-point PsController behind 10-bit ADC/PWM quantisation tracks the double reference loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "psdesign/closed_loop.hpp"
#include "pscontrol/controller.hpp"

using namespace psdesign;

namespace {

constexpr double kT = 0.5, kTv = 0.11, kTw = 0.5;

LoopConfig paper_loop(double eps) {
    LoopConfig c;
    c.eps = eps;
    c.setpoints = {{0.0, 3.0}};
    c.duration = 8.0;
    return c;
}

StepMetrics metrics(const std::vector<TracePoint>& tr) {
    return step_metrics(output_samples(tr), 0.0, 8.0, 0.0, 3.0);
}

// y at the sampling instants from the exact discretisation: input u(n-1) during [n, n+eps),
// u(n) during [n+eps, n+1); the PS law in velocity form; clamp 0..5 V.
std::vector<double> difference_equation(double eps, int samples) {
    const double b1 = std::exp(-eps * kTv / kT), b2 = std::exp(-(1 - eps) * kTv / kT);
    double y = 0, m = 0, u_prev = 0, e1 = 0;
    std::vector<double> ys;
    for (int n = 0; n < samples; ++n) {
        ys.push_back(y);
        const double e = 3.0 - y;
        m = std::clamp(m + (e - e1) + (kTv / 0.5) * e1, 0.0, 5.0);
        e1 = e;
        const double y_eps = b1 * y + (1 - b1) * u_prev;
        y = b2 * y_eps + (1 - b2) * m;
        u_prev = m;
    }
    return ys;
}

}  // namespace

TEST(ClosedLoopReference, SimulatorMatchesTheExactDifferenceEquation) {
    for (double eps : {0.0, 0.5, 1.0}) {
        const auto tr = simulate_loop(paper_loop(eps));
        const auto ys = difference_equation(eps, 60);
        for (int n = 0; n < 60; ++n) {
            const double t = n * kTv;
            const auto it = std::min_element(tr.begin(), tr.end(), [t](const TracePoint& a, const TracePoint& b) {
                return std::fabs(a.t - t) < std::fabs(b.t - t);
            });
            ASSERT_LT(std::fabs(it->t - t), 1e-9);
            EXPECT_NEAR(it->y, ys[n], 1e-9) << "eps " << eps << " n " << n;
        }
    }
}

TEST(ClosedLoopReference, EpsOneIsFastAndSettlesWithinThePaperPrediction) {
    const auto m1 = metrics(simulate_loop(paper_loop(1.0)));
    const auto m0 = metrics(simulate_loop(paper_loop(0.0)));
    RecordProperty("eps1_overshoot_pct", std::to_string(m1.overshoot_pct));
    RecordProperty("eps1_settling_2pct_s", std::to_string(m1.settling_2pct_s));
    // t_reg = 2.84 T_w + T_v = 1.53 s: the 2 % band is reached earlier
    EXPECT_LT(m1.settling_2pct_s, 2.84 * kTw + kTv);
    // The paper says < 1 %; the forward-rectangle law overshoots slightly more (docs/controllers.md).
    EXPECT_LT(m1.overshoot_pct, 1.5);
    EXPECT_GT(m1.overshoot_pct, 0.0);
    // eps = 1 responds faster than eps = 0, as in Fig. 12
    EXPECT_LT(m1.rise_s, m0.rise_s);
    EXPECT_NEAR(m1.ss_error, 0.0, 1e-3);
}

TEST(ClosedLoopReference, EpsZeroIsFirstOrderLikeAndWithinFiveTw) {
    const auto m0 = metrics(simulate_loop(paper_loop(0.0)));
    EXPECT_LT(m0.settling_1pct_s, 5 * kTw);
    EXPECT_LT(m0.overshoot_pct, 0.5);
    EXPECT_NEAR(m0.ss_error, 0.0, 1e-3);
}

TEST(ClosedLoopReference, BackwardRectangleVariantMeetsThePaperOvershootClaim) {
    // Integrating e(n) instead of e(n-1) (eq. 3 summed up to n) gives no overshoot at eps = 1: the
    // paper's "< 1 %" fits this variant; our law follows eq. 4's e(n-1) as printed.
    double m = 0, e1 = 0;
    const auto tr = simulate_loop(paper_loop(1.0), [&](double w, double y) {
        const double e = w - y;
        m = std::clamp(m + (e - e1) + (kTv / 0.5) * e, 0.0, 5.0);
        e1 = e;
        return m;
    });
    const auto mb = metrics(tr);
    EXPECT_LT(mb.overshoot_pct, 1.0);
    EXPECT_LT(mb.settling_2pct_s, 2.84 * kTw + kTv + 0.1);
}

TEST(ClosedLoopReference, FixedPointControllerTracksTheDoubleLoopWithinQuantisation) {
    for (double eps : {0.0, 1.0}) {
        pscontrol::PsController ctl;
        ASSERT_EQ(ctl.configure(pscontrol::kChamrazDefaults), pscontrol::Status::ok);
        ctl.set_mode(pscontrol::Mode::automatic);
        ctl.reset(0);  // start in automatic at 0 V, as the reference does (no transfer sample)
        const auto quantised = [&](double w, double y) {
            const int16_t adc = int16_t(std::clamp(std::floor(y * 1024 / 5.0), 0.0, 1023.0));
            const int16_t wc = int16_t(std::lround(w * 1024 / 5.0));
            return ctl.update(wc, adc) * 5.0 / 1024;
        };
        const auto ti = simulate_loop(paper_loop(eps), quantised);
        const auto tr = simulate_loop(paper_loop(eps));
        ASSERT_EQ(ti.size(), tr.size());
        double worst = 0;
        for (size_t i = 0; i < ti.size(); ++i) worst = std::max(worst, std::fabs(ti[i].y - tr[i].y));
        RecordProperty(eps > 0 ? "eps1_worst_V" : "eps0_worst_V", std::to_string(worst));
        // ADC floor (<= 1 LSB, mean 0.5) and PWM rounding (<= 0.5 LSB) per sample; the loop's gain of
        // ~1 from measurement error to output keeps the sum within 3 LSB
        EXPECT_LT(worst, 3 * 5.0 / 1024) << "eps " << eps;
        const auto mi = step_metrics(output_samples(ti), 0, 8, 0, 3.0);
        EXPECT_LT(std::fabs(mi.ss_error), 5.0 / 1024);  // settles within 1 LSB
    }
}
