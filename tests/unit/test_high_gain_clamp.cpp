// Gains above the full-range headroom (Bengtsson's heating plant: K_P = 22..29 V/V): the law runs with
// its error clamped below 1024 counts (coefficients.hpp, e_max), which must change (almost) nothing the
// plant sees, and sets whose clamp would cut into the proportional range are still refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "pscontrol/controller.hpp"
#include "psdesign/linear_plant.hpp"
#include "psdesign/reference_laws.hpp"
#include "psdesign/ziegler_nichols.hpp"

using namespace pscontrol;

namespace {

// The heating plant as the board sees it (docs/heating.md): 0.46 V/V, L 9 s, T 100 s, 2.57 V ambient.
constexpr double kGain = 0.46, kDead = 9, kLag = 100, kAmbientV = 2.57, kTs = 4.4;

ControllerParams params(const psdesign::PidTuning& t) {
    return {uint16_t(std::lround(t.kp * 1000)), uint32_t(std::lround(t.ti * 1000)), uint32_t(std::lround(t.td * 1000)),
            uint16_t(std::lround(kTs * 1000))};
}

struct Law {
    Algorithm a;
    ControllerParams p;
};

std::vector<Law> table2_laws() {
    const auto pi = psdesign::zn_pi(kGain, kDead, kLag), pid = psdesign::zn_pid(kGain, kDead, kLag);
    return {{Algorithm::euler_pi, params(pi)},
            {Algorithm::euler_pid, params(pid)},
            {Algorithm::bilinear_pi, params(pi)},
            {Algorithm::bilinear_pid, params(pid)}};
}

bool has_pid(Algorithm a) { return a == Algorithm::euler_pid || a == Algorithm::bilinear_pid; }

uint16_t adc(double v) { return uint16_t(std::clamp(std::floor(v * 1024 / 5), 0.0, 1023.0)); }

}  // namespace

TEST(HighGainClamp, BengtssonsHeatingPlantSetsAreAcceptedWithAReducedClamp) {
    for (const Law& l : table2_laws()) {
        Controller ctl{};
        ASSERT_EQ(ctl.configure(l.a, l.p), Status::ok) << int(l.a);
        // a full-range error would overflow int32 with these gains: the clamp is reduced ...
        EXPECT_LT(ctl.error_limit(), 1024) << int(l.a);
        // ... but K_P at the clamp still drives the output two full ranges (2048 counts) past a limit
        EXPECT_GE(l.p.kp_milli / 1000.0 * ctl.error_limit(), 2048.0) << int(l.a);
    }
}

TEST(HighGainClamp, RefusedWhenTheClampWouldCutIntoTheProportionalRange) {
    Controller ctl{};
    ASSERT_EQ(ctl.configure(Algorithm::ps, kChamrazDefaults), Status::ok);
    const Coefficients before = ctl.coefficients();
    // K_R = 1, T_I = 1 ms, T_v = 0.11 s: K_I = 110, sum |b| = 110 needs the clamp at 1024 / 4 = 256 counts,
    // where K_R = 1 gives only 256 counts of output: refused, nothing changed
    EXPECT_EQ(ctl.configure(Algorithm::ps, {1000, 1, 0, 110}), Status::gain_too_high);
    EXPECT_EQ(ctl.coefficients().b0, before.b0);
    EXPECT_EQ(ctl.error_limit(), 1024);
    // the refusal depends on the ratios T_v / T_I and T_D / T_v, not on K_R: K_I = K_R T_v / T_I grows
    // with K_R. K_R = 16 with a slow integral (T_I = 100 s, T_v = 1 ms): sum |b| = 2 K_R = 32 just above
    // the full-range headroom (31): accepted with the clamp at 512 counts (16 x 512 = 8192 >= 2048)
    EXPECT_EQ(ctl.configure(Algorithm::ps, {16000, 100000, 0, 1}), Status::ok);
    EXPECT_EQ(ctl.error_limit(), 512);
    EXPECT_EQ(ctl.configure(Algorithm::ps, {15000, 100000, 0, 1}), Status::ok);
    EXPECT_EQ(ctl.error_limit(), 1024);
}

// One closed loop on the heating plant from ambient (25.7 C) to w: the law maps (w, y) in counts to u
// in counts every T_s; returns the temperature in volts at each sample.
std::vector<double> closed_loop(const std::function<double(int16_t, int16_t)>& law, double w_V, double end_s) {
    auto plant = psdesign::LinearPlant::fopdt(kGain, kDead, kLag);
    std::vector<double> y;
    for (int n = 0; n * kTs <= end_s; ++n) {
        const double t = n * kTs;
        y.push_back(kAmbientV + plant.output(t));
        plant.set_input(t, law(int16_t(adc(w_V)), int16_t(adc(y.back()))) * 5.0 / 1024);
    }
    return y;
}

// The double reference of law a with its error clamped to +-limit counts; its first sample tracks
// output 0 (the controller's bumpless first automatic sample).
std::function<double(int16_t, int16_t)> reference(const Law& l, double limit) {
    const bool pid = has_pid(l.a), recursive = l.a == Algorithm::bilinear_pi || l.a == Algorithm::bilinear_pid;
    const double kp = l.p.kp_milli / 1000.0, ti = l.p.ti_ms / 1000.0, td = l.p.td_ms / 1000.0;
    const psdesign::Limits lim{0, 1024};
    auto euler = std::make_shared<psdesign::RefEuler>(psdesign::euler_coefficients(kp, ti, td, kTs, pid), lim);
    auto bil = std::make_shared<psdesign::RefRecursive>(psdesign::bilinear_coefficients(kp, ti, td, kTs, pid), lim);
    auto first = std::make_shared<bool>(true);
    return [=](int16_t w, int16_t y) {
        const double e = std::clamp(double(w - y), -limit, limit);
        if (*first) {
            *first = false;
            recursive ? bil->track(0, e) : euler->track(0, e);
            return 0.0;
        }
        return recursive ? bil->step(e) : euler->step(e);
    };
}

TEST(HighGainClamp, ClosedLoopOnTheHeatingPlantIsTheSameWithAndWithoutTheClamp) {
    // From ambient to 40 C: errors of up to 290 counts, beyond every reduced clamp (128..512). The law
    // as written (double reference) with the firmware's clamp and with only the +-1024 clamp must give
    // the same temperatures: beyond the clamp the output is at its limit either way. The integer law
    // with its clamp follows the same transient to within ADC counts.
    const double w_V = 4.0;
    for (const Law& l : table2_laws()) {
        Controller ctl{};
        ASSERT_EQ(ctl.configure(l.a, l.p), Status::ok);
        ASSERT_EQ(ctl.set_limits(0, 1024), Status::ok);
        ctl.reset(0);
        ctl.set_mode(Mode::automatic);
        const auto clamped = closed_loop(reference(l, ctl.error_limit()), w_V, 1500);
        const auto full = closed_loop(reference(l, 1024), w_V, 1500);
        const auto integer = closed_loop([&](int16_t w, int16_t y) { return double(ctl.update(w, y)); }, w_V, 1500);
        double clamp_effect = 0, rounding = 0, peak = 0;
        for (size_t n = 0; n < full.size(); ++n) {
            clamp_effect = std::max(clamp_effect, std::fabs(clamped[n] - full[n]));
            if (n * kTs <= 300) rounding = std::max(rounding, std::fabs(integer[n] - clamped[n]));
            peak = std::max(peak, full[n]);
        }
        // Exact for the PI laws and the bilinear PID (saturated whenever the clamp acts). The Euler PID's
        // derivative kd (e - e1) sees the clamped e1 on the first sample back inside the clamp, so its
        // kick there is smaller: measured 0.095 V (< 1 C) at the largest on this plant (docs/controllers.md).
        EXPECT_LT(clamp_effect, l.a == Algorithm::euler_pid ? 0.12 : 1e-9) << int(l.a);
        EXPECT_GT(peak, w_V) << int(l.a);        // the transient reached the setpoint (the loop did work)
        EXPECT_LT(rounding, 0.015) << int(l.a);  // 3 ADC counts through the step response
    }
}
