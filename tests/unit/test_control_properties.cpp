// Property tests of the control library: for random valid parameter sets (the parameter table's ranges,
// lib/psapp) and random w/y sequences, every law
//   - keeps its output inside the limits, and saturation() says which limit it sits on;
//   - leaves saturation within the samples docs/controllers.md documents once the error reverses;
//   - switches manual -> automatic bumpless: no change at the switch, then integral action only.
// Seeded std::mt19937 (the seed is in every failure message); parameter sets the fixed-point law refuses
// (gain too high, ...) are skipped and counted, at least a third of the draws must run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "psapp/param_table.hpp"
#include "pscontrol/controller.hpp"

using namespace pscontrol;

namespace {

constexpr uint32_t kSeed = 20261222;
constexpr int kSetsPerLaw = 400;
const Algorithm kLaws[] = {Algorithm::ps, Algorithm::euler_pi, Algorithm::euler_pid, Algorithm::bilinear_pi,
                           Algorithm::bilinear_pid};
const char* law_name(Algorithm a) { return param_word(uint8_t(first_choice(ParamId::algo) + uint8_t(a))); }

// A draw in [lo, hi] from the generator's own 32-bit values (the standard fixes mt19937's stream).
int64_t draw(std::mt19937& r, int64_t lo, int64_t hi) {
    return lo + int64_t(((uint64_t(r()) << 32) | r()) % uint64_t(hi - lo + 1));
}
// log-uniform over a parameter's range from the table (its ends and small values drawn too)
int32_t random_raw(std::mt19937& r, ParamId id) {
    const int32_t lo = param_min(id), hi = param_max(id);
    switch (draw(r, 0, 7)) {
        case 0: return lo;
        case 1: return hi;
        default: {
            const double a = std::log(double(std::max(lo, 1))), b = std::log(double(hi));
            const double u = double(r()) / 4294967296.0;
            return int32_t(std::clamp<int64_t>(std::llround(std::exp(a + (b - a) * u)), lo, hi));
        }
    }
}

struct Case {
    Algorithm law;
    ControllerParams p;
    std::string text() const {
        char b[120];
        std::snprintf(b, sizeof b, "%s kr=%u ti=%u ms td=%u ms tv=%u ms (seed %u)", law_name(law), unsigned(p.kp_milli),
                      unsigned(p.ti_ms), unsigned(p.td_ms), unsigned(p.ts_ms), unsigned(kSeed));
        return b;
    }
};

// Random valid sets the law accepts, for each law.
std::vector<Case> accepted_cases(std::mt19937& r, Algorithm law, int& refused) {
    std::vector<Case> out;
    refused = 0;
    for (int i = 0; i < kSetsPerLaw; ++i) {
        const Case c{law, {uint16_t(random_raw(r, ParamId::kr)), uint32_t(random_raw(r, ParamId::ti)),
                           uint32_t(random_raw(r, ParamId::td)), uint16_t(random_raw(r, ParamId::tv))}};
        Controller ctl{};
        if (ctl.configure(law, c.p) == Status::ok) out.push_back(c);
        else ++refused;
    }
    return out;
}

// The physical K_I step per sample for error e: K_R T_v / T_I (0 without integral action).
double ki(const ControllerParams& p) { return p.ti_ms ? p.kp_milli * 1e-3 * p.ts_ms / double(p.ti_ms) : 0.0; }

}  // namespace

TEST(ControlProperties, OutputStaysWithinTheLimitsForRandomSequences) {
    std::mt19937 r(kSeed);
    for (Algorithm law : kLaws) {
        int refused = 0;
        const auto cases = accepted_cases(r, law, refused);
        EXPECT_GE(cases.size(), size_t(kSetsPerLaw / 3)) << law_name(law) << ": " << refused << " refused";
        for (const Case& c : cases) {
            Controller ctl{};
            ASSERT_EQ(ctl.configure(c.law, c.p), Status::ok);
            const int16_t lo = int16_t(draw(r, 0, 500)), hi = int16_t(draw(r, lo + 1, 1024));
            ASSERT_EQ(ctl.set_limits(lo, hi), Status::ok);
            ctl.set_mode(Mode::automatic);
            int16_t w = int16_t(draw(r, 0, 1024)), y = int16_t(draw(r, 0, 1024));
            for (int n = 0; n < 300; ++n) {
                // steps, random walks and full-scale jumps; now and then a mode switch or a manual value
                if (draw(r, 0, 9) == 0) w = int16_t(draw(r, 0, 1024));
                y = int16_t(draw(r, 0, 3) == 0 ? draw(r, 0, 1024) : std::clamp<int64_t>(y + draw(r, -20, 20), 0, 1024));
                if (draw(r, 0, 49) == 0) ctl.set_mode(ctl.mode() == Mode::automatic ? Mode::manual : Mode::automatic);
                if (draw(r, 0, 49) == 0) ctl.set_manual_output(int16_t(draw(r, -2000, 2000)));
                const int16_t u = ctl.update(w, y);
                ASSERT_GE(u, lo) << c.text() << " sample " << n;
                ASSERT_LE(u, hi) << c.text() << " sample " << n;
                ASSERT_EQ(u, ctl.output());
                if (ctl.saturation() > 0) {
                    ASSERT_EQ(u, hi) << c.text();
                }
                if (ctl.saturation() < 0) {
                    ASSERT_EQ(u, lo) << c.text();
                }
            }
        }
    }
}

namespace {

// Pinned at the upper limit by a standing error +e_up, then the error reverses to -e_down: the samples
// until saturation() is no longer +1 (the first automatic sample after reset() only re-tracks).
// -1: the law never got pinned (no action that drives it there: e.g. K_R = 0, or no integral action).
int samples_to_leave(const Case& c, int16_t e_up, int16_t e_down) {
    Controller ctl{};
    EXPECT_EQ(ctl.configure(c.law, c.p), Status::ok);
    ctl.set_mode(Mode::automatic);
    ctl.reset(1024);
    for (int i = 0; i < 20; ++i) ctl.update(int16_t(e_up), 0);
    if (ctl.saturation() != 1) return -1;
    for (int n = 1; n <= 100; ++n) {
        ctl.update(0, e_down);
        if (ctl.saturation() != 1) return n;
    }
    return 100;
}

// docs/controllers.md sections 2.1-2.3: "leaves the limit at the next sample" (PS, Euler PI/PID,
// bilinear PI), "at most 2 for the PID" (bilinear PID, u(n) = u(n-2) + ...). That holds while the
// reversed error's proportional drop outweighs the integral's push from the last saturated sample, which
// T_v <= T_I (K_I <= K_R) guarantees. With T_v > T_I (allowed by the table) the PS (K_I e(n-1)) and the
// bilinear laws (trapezoid: K_I' (e(n) + e(n-1))) stay one sample more; the Euler laws (K_I e(n)) never.
int documented_samples(Algorithm a) { return a == Algorithm::bilinear_pid ? 2 : 1; }
int samples_any_set(Algorithm a) {
    switch (a) {
        case Algorithm::euler_pi:
        case Algorithm::euler_pid: return 1;
        case Algorithm::bilinear_pid: return 3;
        default: return 2;
    }
}

}  // namespace

TEST(ControlProperties, LeavesSaturationWithinTheDocumentedSamples) {
    std::mt19937 r(kSeed + 1);
    for (Algorithm law : kLaws) {
        int refused = 0, pinned = 0, pinned_documented = 0;
        for (const Case& c : accepted_cases(r, law, refused)) {
            const int16_t up = int16_t(draw(r, 50, 1024)), down = int16_t(draw(r, 1, 1024));
            const int n = samples_to_leave(c, up, down);
            if (n < 0) continue;  // never pinned: no gain that drives it there
            ++pinned;
            const std::string what = c.text() + ", e +" + std::to_string(up) + " -> -" + std::to_string(down);
            EXPECT_LE(n, samples_any_set(law)) << what;
            if (c.p.ts_ms <= c.p.ti_ms) {
                ++pinned_documented;
                EXPECT_LE(n, documented_samples(law)) << what;
            }
        }
        EXPECT_GT(pinned, kSetsPerLaw / 4) << law_name(law);
        EXPECT_GT(pinned_documented, kSetsPerLaw / 8) << law_name(law);
    }
}

// The reproductions of the case the documentation leaves out (found by the test above, seed 20261222):
// T_v > T_I, the output stays on the limit one sample longer than "the next sample".
TEST(ControlProperties, WithTvAboveTiRecoveryTakesOneSampleMore) {
    EXPECT_EQ(samples_to_leave({Algorithm::ps, {429, 239, 0, 650}}, 696, 547), 2);
    EXPECT_EQ(samples_to_leave({Algorithm::bilinear_pi, {449, 2, 29286, 22}}, 614, 377), 2);
    EXPECT_EQ(samples_to_leave({Algorithm::bilinear_pid, {19, 54, 18, 10000}}, 789, 99), 3);
    // the same laws with T_v <= T_I: as documented
    EXPECT_EQ(samples_to_leave({Algorithm::ps, {429, 650, 0, 239}}, 696, 547), 1);
    EXPECT_EQ(samples_to_leave({Algorithm::bilinear_pi, {449, 22, 0, 2}}, 614, 377), 1);
}

TEST(ControlProperties, ManualToAutomaticIsBumpless) {
    std::mt19937 r(kSeed + 2);
    for (Algorithm law : kLaws) {
        int refused = 0;
        // u(n) = u(n-2) + ...: the bilinear PID's first step spans two half-steps (docs/controllers.md 3)
        const double steps = law == Algorithm::bilinear_pid ? 2 : 1;
        for (const Case& c : accepted_cases(r, law, refused)) {
            Controller ctl{};
            ASSERT_EQ(ctl.configure(c.law, c.p), Status::ok);
            const int16_t m = int16_t(draw(r, 0, 1024));
            const int16_t w = int16_t(draw(r, 0, 1024)), y = int16_t(draw(r, 0, 1024));
            ctl.set_manual_output(m);
            for (int i = 0; i < 5; ++i) ASSERT_EQ(ctl.update(w, y), m) << c.text();
            ctl.set_mode(Mode::automatic);
            const int at_switch = ctl.update(w, y);
            EXPECT_EQ(at_switch, m) << c.text() << ": a kick at the switch";
            // then integral action only: K_I e (the error as the law clamps it), no K_R e step
            const int e = std::clamp<int>(w - y, -ctl.error_limit(), ctl.error_limit());
            const double want = std::clamp(m + steps * ki(c.p) * e, 0.0, 1024.0);
            const int next = ctl.update(w, y);
            ASSERT_NEAR(next, want, 1.0) << c.text() << ": m " << m << ", e " << e;
        }
    }
}
