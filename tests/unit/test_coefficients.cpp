// Integer coefficient design against a double-precision reference and against Bengtsson's Table 2.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "pscontrol/coefficients.hpp"
#include "pscontrol/controller.hpp"
#include "psdesign/reference_laws.hpp"
#include "psdesign/ziegler_nichols.hpp"

using namespace pscontrol;

namespace {

// The stated worst case of design_*: 0.5 Q16 step from the final rounding + 2 Q23 half-steps.
constexpr double kCoefficientBoundQ16 = 0.5 + 2.0 / 128.0;


void expect_within_pct(double actual, double expected, double pct, const char* what) {
    EXPECT_NEAR(actual, expected, std::fabs(expected) * pct / 100.0) << what;
}

}  // namespace

TEST(Table2, BengtssonMeasuredStepGivesPublishedCoefficients) {
    // Bengtsson section 3.1: ADC 621 -> 809 for PWM 13107 -> 39322, L = 9 s, T = 100 s, Ts = 4.4 s.
    const double k = psdesign::step_gain(621, 809, 13107, 39322);
    EXPECT_NEAR(k, 0.0071, 0.0001);  // the paper truncates 0.00717 to 0.0071
    const auto pi = psdesign::zn_pi(k, 9.0, 100.0);
    const auto pid = psdesign::zn_pid(k, 9.0, 100.0);
    const double ts = 4.4;
    const auto epi = psdesign::euler_pi(pi, ts);
    expect_within_pct(epi.kp, 1395, 0.5, "Euler PI kp");
    // Table 2 prints 277; Kp Ts / Ti = 1394.4 * 4.4 / 27 = 227 (misprint, see docs/controllers.md).
    expect_within_pct(epi.ki, 227, 0.5, "Euler PI ki");
    EXPECT_GT(std::fabs(epi.ki - 277), 40.0);
    const auto epid = psdesign::euler_pid(pid, ts);
    expect_within_pct(epid.kp, 1860, 0.5, "Euler PID kp");
    expect_within_pct(epid.ki, 455, 0.5, "Euler PID ki");
    expect_within_pct(epid.kd, 1902, 0.5, "Euler PID kd");
    const auto bpi = psdesign::bilinear_pi(pi, ts);
    expect_within_pct(bpi.b0, 1509, 0.5, "bilinear PI b0");
    expect_within_pct(bpi.b1, -1281, 0.5, "bilinear PI b1");
    const auto bpid = psdesign::bilinear_pid(pid, ts);
    expect_within_pct(bpid.b0, 5892, 0.5, "bilinear PID b0");
    expect_within_pct(bpid.b1, -7154, 0.5, "bilinear PID b1");
    expect_within_pct(bpid.b2, 2172, 0.5, "bilinear PID b2");
}

TEST(Table2, ReferenceLawCoefficientsMatchTheDesignTable) {
    // Two independent derivations of eq. 20/21 (expanded by hand in reference_laws vs. as printed in
    // the paper in ziegler_nichols) must agree.
    const psdesign::PidTuning t{1394.4, 27.0, 4.5};
    const auto a = psdesign::bilinear_pid(t, 4.4);
    const auto b = psdesign::bilinear_coefficients(t.kp, t.ti, t.td, 4.4, true);
    EXPECT_NEAR(a.b0, b.b0, 1e-9 * std::fabs(a.b0));
    EXPECT_NEAR(a.b1, b.b1, 1e-9 * std::fabs(a.b1));
    EXPECT_NEAR(a.b2, b.b2, 1e-9 * std::fabs(a.b2));
}

TEST(IntegerDesign, MatchesDoubleReferenceWithinStatedBound) {
    std::mt19937 rng(20261213);
    std::uniform_int_distribution<int> kp(0, kKpMilliMax), ts(kTsMsMin, kTsMsMax);
    std::uniform_int_distribution<uint32_t> ti(0, kTiMsMax), td(0, kTdMsMax);
    std::uniform_int_distribution<int> small(1, 3000);
    int accepted = 0, refused = 0;
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
        // Mix the full ranges with the small values a student actually types.
        ControllerParams p;
        p.kp_milli = uint16_t(i % 2 ? kp(rng) : small(rng));
        p.ti_ms = i % 3 ? ti(rng) : uint32_t(small(rng));
        p.td_ms = i % 5 ? td(rng) % 20000 : 0;
        p.ts_ms = uint16_t(i % 2 ? ts(rng) : small(rng) % 500 + 1);
        const double k = p.kp_milli / 1000.0, tid = p.ti_ms / 1000.0, tdd = p.td_ms / 1000.0,
                     tsd = p.ts_ms / 1000.0;
        auto check = [&](double exact, int32_t got) {
            const double err = std::fabs(got - exact * 65536.0);
            worst = std::max(worst, err);
            EXPECT_LE(err, kCoefficientBoundQ16) << "kp=" << p.kp_milli << " ti=" << p.ti_ms
                                                 << " td=" << p.td_ms << " ts=" << p.ts_ms;
        };
        PsCoefficients ps;
        if (design_ps(p, ps) == Status::ok) {
            const auto r = psdesign::ps_coefficients(k, tid, tsd);
            check(r.kp, ps.kp);
            check(r.ki, ps.ki);
            ++accepted;
        } else {
            ++refused;
        }
        for (bool d : {false, true}) {
            EulerCoefficients eu;
            if (design_euler(p, d, eu) == Status::ok) {
                const auto r = psdesign::euler_coefficients(k, tid, tdd, tsd, d);
                check(r.kp, eu.kp);
                check(r.ki, eu.ki);
                check(r.kd, eu.kd);
            }
            RecursiveCoefficients bl;
            if (design_bilinear(p, d, bl) == Status::ok) {
                const auto r = psdesign::bilinear_coefficients(k, tid, tdd, tsd, d);
                EXPECT_EQ(bl.a1, r.a1);
                EXPECT_EQ(bl.a2, r.a2);
                check(r.b0, bl.b0);
                check(r.b1, bl.b1);
                check(r.b2, bl.b2);
            }
        }
    }
    EXPECT_GT(accepted, 5000);
    EXPECT_GT(refused, 100);  // the sweep reaches the headroom limit, too
    RecordProperty("worst_error_q16_steps", std::to_string(worst));
}

TEST(IntegerDesign, RefusesEachOutOfRangeParameterByName) {
    PsCoefficients c{};
    ControllerParams p = kChamrazDefaults;
    p.kp_milli = kKpMilliMax + 1;
    EXPECT_EQ(design_ps(p, c), Status::kp_out_of_range);
    p = kChamrazDefaults;
    p.ti_ms = kTiMsMax + 1;
    EXPECT_EQ(design_ps(p, c), Status::ti_out_of_range);
    p = kChamrazDefaults;
    p.td_ms = kTdMsMax + 1;
    EXPECT_EQ(design_ps(p, c), Status::td_out_of_range);
    p = kChamrazDefaults;
    p.ts_ms = 0;
    EXPECT_EQ(design_ps(p, c), Status::ts_out_of_range);
    p.ts_ms = kTsMsMax + 1;
    EXPECT_EQ(design_ps(p, c), Status::ts_out_of_range);
    EXPECT_STREQ(status_text(Status::ts_out_of_range), "tv out of range");
}

TEST(IntegerDesign, RefusesGainsThatCouldOverflowAndKeepsTheOldSet) {
    PsController ctl;
    ASSERT_EQ(ctl.configure(kChamrazDefaults), Status::ok);
    const PsCoefficients before = ctl.coefficients();
    // K_R = 30, T_v = 10 s, T_I = 1 ms: K_R T_v / T_I = 3e5 cannot be represented.
    EXPECT_EQ(ctl.configure({30000, 1, 0, 10000}), Status::gain_too_high);
    EXPECT_EQ(ctl.coefficients().kp, before.kp);
    EXPECT_EQ(ctl.coefficients().ki, before.ki);
    // K_R = 1, T_v = 0.11 s, T_I = 1 ms: K_I = 110 is representable, but only with the error clamped to
    // 256 counts, where K_R drives the output 256 counts: refused (test_high_gain_clamp.cpp)
    EXPECT_EQ(ctl.configure({1000, 1, 0, 110}), Status::gain_too_high);
    EXPECT_EQ(ctl.coefficients().kp, before.kp);
}

TEST(IntegerDesign, EveryLawRefusesATermTooLargeToRepresent) {
    // design() has no test of its own for a term at its 2^29 cap (K_I' or K_D' far beyond int32 in
    // Q16): each law's kernel coefficients then sum to more than the headroom, so check() refuses.
    const Algorithm all[] = {Algorithm::ps, Algorithm::euler_pi, Algorithm::euler_pid, Algorithm::bilinear_pi,
                             Algorithm::bilinear_pid};
    for (Algorithm a : all) {
        Coefficients c{};
        // K_I = 30 * 10 s / 1 ms = 3e5
        EXPECT_EQ(design(a, {30000, 1, 0, 10000}, c), Status::gain_too_high) << int(a);
        EXPECT_EQ(design(a, {1000, 1, 0, 10000}, c), Status::gain_too_high) << int(a);  // K_I = 1e4, K_P = 1
    }
    for (Algorithm a : {Algorithm::euler_pid, Algorithm::bilinear_pid}) {
        Coefficients c{};
        // K_D' = 2 K_P T_D / T_s = 2e5 and 200 (K_P = 1 and 0.001, T_D = 100 s, T_s = 1 ms)
        EXPECT_EQ(design(a, {1000, 0, 100000, 1}, c), Status::gain_too_high) << int(a);
        EXPECT_EQ(design(a, {1, 0, 100000, 1}, c), Status::gain_too_high) << int(a);
        // just inside: |b0| + |b1| + |b2| = 28 for Euler kd = 7 (T_D = 7 s) and bilinear K_D' = 7 (3.5 s)
        EXPECT_EQ(design(a, {1, 0, a == Algorithm::euler_pid ? 7000u : 3500u, 1}, c), Status::ok) << int(a);
    }
}

TEST(IntegerDesign, BengtssonsOwnIntegersAreRefusedForATenBitActuator) {
    // Table 2's bilinear PI drives a 16-bit PWM from a 10-bit ADC; in this library's +-1024-count
    // scaling its gain of ~1500 would overflow, and set_coefficients says so instead of wrapping.
    BilinearPi ctl;
    const RecursiveCoefficients table2{1, 0, 1509 * 65536, -1281 * 65536, 0};
    EXPECT_EQ(ctl.set_coefficients(table2), Status::gain_too_high);
}

TEST(Recursion, JuryRuleAgreesWithNumericRootsForEverySmallIntegerPair) {
    for (int a1 = -4; a1 <= 4; ++a1) {
        for (int a2 = -4; a2 <= 4; ++a2) {
            // roots of z^2 - a1 z - a2
            const std::complex<double> disc = std::sqrt(std::complex<double>(a1 * a1 + 4.0 * a2, 0));
            const std::complex<double> r1 = (double(a1) + disc) / 2.0, r2 = (double(a1) - disc) / 2.0;
            const double m1 = std::abs(r1), m2 = std::abs(r2);
            const bool repeated_on_circle = std::abs(r1 - r2) < 1e-9 && std::fabs(m1 - 1) < 1e-9;
            const bool stable = m1 <= 1 + 1e-9 && m2 <= 1 + 1e-9 && !repeated_on_circle;
            const RecursiveCoefficients c{int8_t(a1), int8_t(a2), 65536, 0, 0};
            EXPECT_EQ(check_recursive(c) == Status::ok, stable) << "a1=" << a1 << " a2=" << a2;
        }
    }
    // the int8 extremes, where a careless |a| would overflow
    for (int a : {-128, -127, 127})
        for (int b : {-128, -1, 0, 1, 127}) {
            EXPECT_EQ(check_recursive({int8_t(a), int8_t(b), 65536, 0, 0}), Status::unstable_recursion) << a << " " << b;
            EXPECT_EQ(check_recursive({int8_t(b), int8_t(a), 65536, 0, 0}), Status::unstable_recursion) << b << " " << a;
        }
}

TEST(Recursion, UnstableSetIsRefusedAndTheControllerKeepsItsCoefficients) {
    BilinearPid ctl;
    ASSERT_EQ(ctl.configure({1000, 500, 20, 110}), Status::ok);
    const RecursiveCoefficients good = ctl.coefficients();
    EXPECT_EQ(good.a1, 0);
    EXPECT_EQ(good.a2, 1);
    // u(n) = 2 u(n-1) - u(n-2) + ...: a double integrator, the homogeneous solution grows linearly.
    EXPECT_EQ(ctl.set_coefficients({2, -1, 65536, -65536, 0}), Status::unstable_recursion);
    // u(n) = u(n-1) + u(n-2) + ...: Fibonacci growth, root 1.618.
    EXPECT_EQ(ctl.set_coefficients({1, 1, 65536, -65536, 0}), Status::unstable_recursion);
    EXPECT_EQ(ctl.coefficients().b0, good.b0);
    EXPECT_EQ(ctl.coefficients().a2, 1);
    // A PI recursion may not carry second-order terms.
    BilinearPi pi;
    EXPECT_EQ(pi.set_coefficients({0, 1, 65536, 0, 0}), Status::coefficients_invalid);
}
