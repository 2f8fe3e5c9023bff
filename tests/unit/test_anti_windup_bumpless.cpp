// Anti-reset-windup and bumpless transfer of every law.
//  ARW: 500 samples with the output pinned at the upper limit by a large error, then the error changes
//  sign. The fixed-point law must leave the limit within the stated number of samples; the same law
//  without ARW (the double reference with an unlimited state) is shown to take far longer.
//  Bumpless: manual -> automatic and automatic -> manual change the output by <= 1 count at the switch,
//  and the first automatic step is integral action only (no K_P e step).
#include <gtest/gtest.h>

#include <cmath>

#include "pscontrol/controller.hpp"
#include "psdesign/reference_laws.hpp"

using namespace pscontrol;
using psdesign::Limits;

namespace {

// The paper's PS parameters for every law (T_D = 20 ms for the PID laws).
constexpr ControllerParams kParams = {1000, 500, 20, 110};
constexpr int kWindupSamples = 500;
constexpr int16_t kHigh = 1024;

template <class Ctl>
int samples_to_leave_limit_int() {
    Ctl ctl;
    EXPECT_EQ(ctl.configure(kParams), Status::ok);
    ctl.set_mode(Mode::automatic);
    for (int i = 0; i < kWindupSamples; ++i) ctl.update(800, 0);  // e = +800: pinned high
    EXPECT_EQ(ctl.output(), kHigh);
    for (int n = 1; n <= 5000; ++n)
        if (ctl.update(800, 850) < kHigh) return n;  // e = -50
    return 5000;
}

template <class Ref>
int samples_to_leave_limit_ref(Ref ref) {
    for (int i = 0; i < kWindupSamples; ++i) ref.step(800);
    for (int n = 1; n <= 5000; ++n)
        if (ref.step(-50) < kHigh) return n;
    return 5000;
}

const Limits kLim{0.0, double(kHigh)};

}  // namespace

TEST(AntiWindup, PsVelocityFormRecoversInOneSample) {
    EXPECT_EQ(samples_to_leave_limit_int<PsController>(), 1);
    const auto c = psdesign::ps_coefficients(1.0, 0.5, 0.11);
    const int naive = samples_to_leave_limit_ref(psdesign::RefPs(c, kLim, false));
    EXPECT_GT(naive, 1000);  // the unclamped sum wound up by 500 * 0.22 * 800 counts
    RecordProperty("without_arw_samples", naive);
}

TEST(AntiWindup, EulerPiRecoversInOneSample) {
    EXPECT_EQ(samples_to_leave_limit_int<EulerPi>(), 1);
    const auto c = psdesign::euler_coefficients(1.0, 0.5, 0.0, 0.11, false);
    EXPECT_GT(samples_to_leave_limit_ref(psdesign::RefEuler(c, kLim, false)), 1000);
}

TEST(AntiWindup, EulerPidRecoversInOneSample) {
    EXPECT_EQ(samples_to_leave_limit_int<EulerPid>(), 1);
    const auto c = psdesign::euler_coefficients(1.0, 0.5, 0.02, 0.11, true);
    EXPECT_GT(samples_to_leave_limit_ref(psdesign::RefEuler(c, kLim, false)), 1000);
}

TEST(AntiWindup, BilinearPiRecoversInOneSample) {
    EXPECT_EQ(samples_to_leave_limit_int<BilinearPi>(), 1);
    const auto c = psdesign::bilinear_coefficients(1.0, 0.5, 0.0, 0.11, false);
    EXPECT_GT(samples_to_leave_limit_ref(psdesign::RefRecursive(c, kLim, false)), 1000);
}

TEST(AntiWindup, BilinearPidRecoversWithinTwoSamples) {
    // u(n) = u(n-2) + ...: the odd and even samples each start from a clamped past output.
    EXPECT_LE(samples_to_leave_limit_int<BilinearPid>(), 2);
    const auto c = psdesign::bilinear_coefficients(1.0, 0.5, 0.02, 0.11, true);
    EXPECT_GT(samples_to_leave_limit_ref(psdesign::RefRecursive(c, kLim, false)), 1000);
}

namespace {

// Manual at 300 counts with a standing error of +400 counts, then automatic.
// Returns {output at the switching sample, change at the next sample}.
template <class Ctl>
std::pair<int, int> manual_to_auto() {
    Ctl ctl;
    EXPECT_EQ(ctl.configure(kParams), Status::ok);
    ctl.set_manual_output(300);
    for (int i = 0; i < 20; ++i) EXPECT_EQ(ctl.update(600, 200), 300);
    ctl.set_mode(Mode::automatic);
    const int at_switch = ctl.update(600, 200);
    const int next = ctl.update(600, 200);
    return {at_switch, next - at_switch};
}

template <class Ctl>
int auto_to_manual_change() {
    Ctl ctl;
    EXPECT_EQ(ctl.configure(kParams), Status::ok);
    ctl.set_mode(Mode::automatic);
    for (int i = 0; i < 7; ++i) ctl.update(600, int16_t(100 + 20 * i));
    const int before = ctl.output();
    ctl.set_mode(Mode::manual);
    EXPECT_EQ(ctl.manual_output(), before);
    return ctl.update(600, 330) - before;  // the error keeps changing: manual ignores it
}

// K_I e per sample in counts for kParams and e = 400: K_R T_v / T_I = 0.22.
constexpr double kIntegralStep = 0.22 * 400;
constexpr double kProportionalStep = 1.0 * 400;

}  // namespace

TEST(Bumpless, ManualToAutoHasNoProportionalKick) {
    auto check = [](std::pair<int, int> r, double integral_steps, const char* law) {
        EXPECT_LE(std::abs(r.first - 300), 1) << law;
        EXPECT_NEAR(r.second, integral_steps * kIntegralStep, 1.0) << law;
        EXPECT_LT(r.second, kProportionalStep / 2) << law;
    };
    check(manual_to_auto<PsController>(), 1, "ps");
    check(manual_to_auto<EulerPi>(), 1, "euler-pi");
    check(manual_to_auto<EulerPid>(), 1, "euler-pid");
    check(manual_to_auto<BilinearPi>(), 1, "bilinear-pi");
    // u(n) = u(n-2) + ...: the first step spans two half-steps of the trapezoidal integral.
    check(manual_to_auto<BilinearPid>(), 2, "bilinear-pid");
}

TEST(Bumpless, AutoToManualKeepsTheOutput) {
    EXPECT_LE(std::abs(auto_to_manual_change<PsController>()), 1);
    EXPECT_LE(std::abs(auto_to_manual_change<EulerPi>()), 1);
    EXPECT_LE(std::abs(auto_to_manual_change<EulerPid>()), 1);
    EXPECT_LE(std::abs(auto_to_manual_change<BilinearPi>()), 1);
    EXPECT_LE(std::abs(auto_to_manual_change<BilinearPid>()), 1);
}

TEST(Bumpless, ParameterChangeInAutomaticDoesNotJump) {
    EulerPi ctl;  // positional: a naive K_P change would jump by dK_P * e
    ASSERT_EQ(ctl.configure(kParams), Status::ok);
    ctl.set_mode(Mode::automatic);
    for (int i = 0; i < 10; ++i) ctl.update(600, 400);
    const int before = ctl.output();
    ASSERT_EQ(ctl.configure({3000, 500, 0, 110}), Status::ok);
    EXPECT_EQ(ctl.update(600, 400), before);
}

TEST(Reset, GoesToTheGivenOutputAndHoldsWithZeroError) {
    BilinearPid ctl;
    ASSERT_EQ(ctl.configure(kParams), Status::ok);
    ctl.set_mode(Mode::automatic);
    ctl.update(900, 0);
    ctl.update(900, 0);
    ctl.reset(512);
    EXPECT_EQ(ctl.output(), 512);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(ctl.update(300, 300), 512);
    ctl.reset(5000);  // clamped to the limits
    EXPECT_EQ(ctl.output(), 1024);
}

TEST(Limits, InvalidLimitsAreRefusedAndChangeNothing) {
    PsController ctl;
    EXPECT_EQ(ctl.set_limits(10, 5), Status::limits_invalid);
    EXPECT_EQ(ctl.set_limits(-2000, 0), Status::limits_invalid);
    EXPECT_EQ(ctl.set_limits(0, 1025), Status::limits_invalid);
    ctl.set_manual_output(2000);
    ctl.update(0, 0);
    EXPECT_EQ(ctl.output(), 1024);  // default limits 0..1024 still in force
}
