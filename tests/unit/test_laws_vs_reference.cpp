// The fixed-point laws against the double-precision reference laws (reference_laws.hpp), given the same
// (quantised) coefficients: 10^5 random steps per law over random valid parameters and limits, plus
// adversarial sequences at the headroom limit. Bound: |u_int - u_ref| <= 0.5 count, because the Q16
// state is exact and only the final rounding to counts differs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "pscontrol/controller.hpp"
#include "psdesign/reference_laws.hpp"

using namespace pscontrol;
using psdesign::Limits;

namespace {

constexpr double kOutputBound = 0.5 + 1e-9;

double q16(int32_t v) { return v / 65536.0; }

psdesign::RefPs make_ref(const PsCoefficients& c, Limits l) { return {{q16(c.kp), q16(c.ki)}, l}; }
psdesign::RefEuler make_ref(const EulerCoefficients& c, Limits l, bool d) {
    return {{q16(c.kp), q16(c.ki), d ? q16(c.kd) : 0.0}, l};
}
psdesign::RefRecursive make_ref(const RecursiveCoefficients& c, Limits l) {
    return {{c.a1, c.a2, q16(c.b0), q16(c.b1), q16(c.b2)}, l};
}

template <class Ctl>
auto reference_for(const Ctl& ctl, Limits l) {
    if constexpr (std::is_same_v<Ctl, PsController>) return make_ref(ctl.coefficients(), l);
    else if constexpr (std::is_same_v<Ctl, EulerPi>) return make_ref(ctl.coefficients(), l, false);
    else if constexpr (std::is_same_v<Ctl, EulerPid>) return make_ref(ctl.coefficients(), l, true);
    else return make_ref(ctl.coefficients(), l);
}

// The error the law runs on: w - y clamped to the law's error limit (1024 counts unless its gains needed
// a smaller clamp, coefficients.hpp e_max); the reference gets the same.
int16_t clamp_error(int w, int y, int limit) { return int16_t(std::clamp(w - y, -limit, limit)); }

struct Inputs {
    std::mt19937 rng;
    int w = 0, y = 0, style = 0;
    explicit Inputs(unsigned seed) : rng(seed) {}
    void next() {
        std::uniform_int_distribution<int> full(-1024, 1024), small(-8, 8);
        switch (style) {
            case 0: w = full(rng); y = full(rng); break;                      // anything
            case 1: w = std::clamp(w + small(rng), -1024, 1024);              // slow drift
                    y = std::clamp(y + small(rng), -1024, 1024); break;
            default: w = (rng() & 1) ? 1024 : -1024; y = -w; break;          // extremes
        }
    }
};

template <class Ctl>
ControllerParams random_valid_params(Ctl& ctl, std::mt19937& rng, bool wide) {
    // wide: up to the largest K_P (30), so that some sets run with a reduced error clamp (they saturate
    // more often, so only some blocks use them)
    std::uniform_int_distribution<int> kp(0, wide ? 30000 : 12000), ts(1, wide ? 5000 : 2000),
        ti(0, wide ? 40000 : 20000), td(0, wide ? 5000 : 3000);
    for (;;) {
        ControllerParams p{uint16_t(kp(rng)), uint32_t(ti(rng)), uint32_t(td(rng)), uint16_t(ts(rng))};
        if (ctl.configure(p) == Status::ok) return p;
    }
}

template <class Ctl>
void run_random_steps(unsigned seed, int steps) {
    std::mt19937 rng(seed);
    Inputs in(seed + 1);
    double worst = 0;
    int saturated = 0, inside = 0, clamped_sets = 0;
    for (int block = 0; block < steps / 1000; ++block) {
        Ctl ctl;
        random_valid_params(ctl, rng, block % 4 == 3);
        const int limit = ctl.error_limit();
        clamped_sets += limit < 1024;
        std::uniform_int_distribution<int> lo_d(-1024, 0), span(0, 2048);
        const int16_t lo = int16_t(block % 2 ? 0 : lo_d(rng));
        const int16_t hi = int16_t(block % 2 ? 1024 : std::min(1024, lo + span(rng)));
        ASSERT_EQ(ctl.set_limits(lo, hi), Status::ok);
        const int16_t u0 = int16_t((lo + hi) / 2);
        ctl.reset(u0);
        ctl.set_mode(Mode::automatic);
        auto ref = reference_for(ctl, Limits{double(lo), double(hi)});
        in.style = block % 3;
        in.next();
        // the first automatic sample is the bumpless transfer: both sides track
        EXPECT_EQ(ctl.update(int16_t(in.w), int16_t(in.y)), u0);
        ref.track(u0, clamp_error(in.w, in.y, limit));
        for (int i = 1; i < 1000; ++i) {
            in.next();
            const int16_t u = ctl.update(int16_t(in.w), int16_t(in.y));
            const double r = ref.step(clamp_error(in.w, in.y, limit));
            const double err = std::fabs(u - r);
            worst = std::max(worst, err);
            ASSERT_LE(err, kOutputBound) << "block " << block << " step " << i << " int " << u << " ref " << r;
            ASSERT_GE(u, lo);
            ASSERT_LE(u, hi);
            (ctl.saturation() ? saturated : inside)++;
        }
    }
    EXPECT_GT(saturated, steps / 20);  // both regimes were exercised
    EXPECT_GT(inside, steps / 20);
    EXPECT_GT(clamped_sets, 0);  // the reduced clamp was exercised
    ::testing::Test::RecordProperty("worst_output_error_counts", std::to_string(worst));
}

// Largest K_P the law accepts for the given times: the edge of the fixed-point headroom.
template <class Ctl>
uint16_t largest_gain(Ctl& ctl, uint32_t ti, uint32_t td, uint16_t ts) {
    uint16_t lo = 0, hi = kKpMilliMax;
    while (lo < hi) {
        uint16_t mid = uint16_t((lo + hi + 1) / 2);
        if (ctl.configure({mid, ti, td, ts}) == Status::ok) lo = mid; else hi = uint16_t(mid - 1);
    }
    EXPECT_EQ(ctl.configure({lo, ti, td, ts}), Status::ok);
    return lo;
}

template <class Ctl>
void run_extremes(uint32_t ti, uint32_t td, uint16_t ts) {
    Ctl ctl;
    const uint16_t kp = largest_gain(ctl, ti, td, ts);
    ASSERT_GT(kp, 0);
    ASSERT_EQ(ctl.set_limits(-1024, 1024), Status::ok);
    ctl.reset(0);
    ctl.set_mode(Mode::automatic);
    auto ref = reference_for(ctl, Limits{-1024.0, 1024.0});
    ctl.update(1024, -1024);
    const int limit = ctl.error_limit();
    ref.track(0, limit);
    // full-scale error reversals every sample, then every 7 samples, then a constant full-scale error
    for (int i = 0; i < 3000; ++i) {
        int s = i < 1000 ? (i % 2 ? 1 : -1) : i < 2000 ? ((i / 7) % 2 ? 1 : -1) : 1;
        const int16_t u = ctl.update(int16_t(1024 * s), int16_t(-1024 * s));
        const double r = ref.step(clamp_error(1024 * s, -1024 * s, limit));
        ASSERT_LE(std::fabs(u - r), kOutputBound) << "kp=" << kp << " step " << i;
    }
}

}  // namespace

TEST(LawsVsReference, PsRandomSteps) { run_random_steps<PsController>(1, 100000); }
TEST(LawsVsReference, EulerPiRandomSteps) { run_random_steps<EulerPi>(2, 100000); }
TEST(LawsVsReference, EulerPidRandomSteps) { run_random_steps<EulerPid>(3, 100000); }
TEST(LawsVsReference, BilinearPiRandomSteps) { run_random_steps<BilinearPi>(4, 100000); }
TEST(LawsVsReference, BilinearPidRandomSteps) { run_random_steps<BilinearPid>(5, 100000); }

TEST(LawsVsReference, NoOverflowAtTheHeadroomLimit) {
    for (uint16_t ts : {1, 110, 10000}) {
        for (uint32_t ti : {0u, 1u, 500u, 1000000u}) {
            run_extremes<PsController>(ti, 0, ts);
            run_extremes<EulerPi>(ti, 0, ts);
            run_extremes<BilinearPi>(ti, 0, ts);
            for (uint32_t td : {0u, 1u, 1000u}) {
                run_extremes<EulerPid>(ti, td, ts);
                run_extremes<BilinearPid>(ti, td, ts);
            }
        }
    }
}

TEST(LawsVsReference, InputsBeyondTheSignalRangeAreClamped) {
    PsController ctl;
    ASSERT_EQ(ctl.configure(kChamrazDefaults), Status::ok);
    ctl.set_mode(Mode::automatic);
    ctl.update(0, 0);
    // w - y would overflow int16 without the clamp (int is 16 bits on the AVR)
    const int16_t u = ctl.update(32767, -32768);
    EXPECT_EQ(ctl.error(), 1024);
    EXPECT_EQ(u, 1024);
}
