// What pssoak's random streams found (docs/testing.md, "What the soak found"), pinned.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>

#include "firmware_board.hpp"

using namespace fwtest;

namespace {

// The loop with a tuning, the load on, a setpoint step; |y - w| / w at `checks` instants after `settle` s.
double worst_tracking_pct(const char* const* sets, int n, double w, double settle) {
    FirmwareBoard f;
    for (int i = 0; i < n; ++i) EXPECT_EQ(f.ask(sets[i]).substr(0, 3), "ok ") << sets[i];
    f.board.set_load(true, 20000);
    char cmd[32];
    std::snprintf(cmd, sizeof cmd, "set w %.3f", w);
    EXPECT_EQ(f.ask(cmd).substr(0, 3), "ok ");
    const double t0 = f.board.sim().time();
    double worst = 0;
    for (int k = 0; k < 20; ++k) {
        f.run_until(t0 + settle + 0.05 * k);
        worst = std::max(worst, 100 * std::abs(f.board.plant().output(f.board.sim().time()) - w) / w);
    }
    return worst;
}

}  // namespace

// (The `events` listing one line off its count, found by `pssoak --hours 1 --seed 2`, is gone since
// protocol 3: one walk lists and counts. The soak checks every listing against its count exactly.)

// Bengtsson's bilinear PID (eq. 21, u(n) = u(n-2) + ...) has a pole of its own at z = -1: Tustin's
// derivative has infinite gain at the Nyquist frequency. That is the law as published, not a defect of
// this firmware, and docs/controllers.md ("The bilinear PID's Nyquist mode") tells users what it does on
// the RC. These tests pin the two cases pssoak met; a change of the law (a derivative filter, say) fails
// them, and the docs must change with it.

// With T_D > 0 on the RC with the 20 kOhm load and eps near 0: the output alternates 0 V / 5 V every
// sample and y stays ~30 % below w (the clamped past outputs pin the even and odd samples' chains at
// opposite limits).
TEST(BilinearPidNyquistMode, WithTdTheOutputLocksBetweenTheLimits) {
    const char* sets[] = {"set algo bilinear-pid", "set kr 0.642", "set ti 0.923", "set td 0.019", "set tv 0.045",
                          "set eps 0.018"};
    EXPECT_GT(worst_tracking_pct(sets, 6, 2.323, 30), 10.0);
}

// Without T_D the numerator cancels the pole at z = -1, so a sample-to-sample alternation, once the step's
// saturation excited it, never decays (here 2.67 V / 3.25 V every 96 ms for minutes) and y ripples by more
// than 1 % of w.
TEST(BilinearPidNyquistMode, WithoutTdAnAlternationStays) {
    const char* sets[] = {"set algo bilinear-pid", "set kr 1.864", "set ti 0.445", "set tv 0.096", "set eps 0.704"};
    EXPECT_GT(worst_tracking_pct(sets, 5, 2.957, 40), 1.0);
}
