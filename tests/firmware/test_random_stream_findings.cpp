// Reproductions of what pssoak's random streams found (docs/testing-soak.md, "Findings"). Each test
// states the documented behaviour and fails on the present firmware / library, so it is DISABLED_ until
// the fix lands (run: firmware_tests --gtest_also_run_disabled_tests --gtest_filter='RandomStreamFindings.*').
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

// (The `events` listing one line off its count is reproduced by `pssoak --hours 1 --seed 2
// --no-tolerance`: the soak's exact stream, at 00:09:16.199; a scan of `events` at every 0.25 ms after a
// `set` did not meet it.)

// The bilinear PID (Bengtsson eq. 21, u(n) = u(n-2) + ...) with T_D > 0 on the RC with the 20 kOhm load
// and eps near 0: the output alternates 0 V / 5 V every sample and y stays ~30 % below w (pssoak seed 1,
// before the bilinear PID left its tracking checks). Tustin's derivative has infinite gain at the
// Nyquist frequency (its pole at z = -1), and the clamped past outputs keep the even and odd samples'
// chains pinned at opposite limits.
TEST(RandomStreamFindings, DISABLED_BilinearPidWithTdSettlesOnTheLoadedRc) {
    const char* sets[] = {"set algo bilinear-pid", "set kr 0.642", "set ti 0.923", "set td 0.019", "set tv 0.045",
                          "set eps 0.018"};
    EXPECT_LE(worst_tracking_pct(sets, 6, 2.323, 30), 1.0);
}

// The same law without T_D: its numerator cancels the pole at z = -1, so a sample-to-sample alternating
// part of the output, once the step excited it, never decays (here 2.67 V / 3.25 V every 96 ms for
// minutes), and y ripples by more than 1 % of w (found by pssoak seed 1 in an earlier version of its stream).
TEST(RandomStreamFindings, DISABLED_BilinearPidWithoutTdHasNoStandingAlternation) {
    const char* sets[] = {"set algo bilinear-pid", "set kr 1.864", "set ti 0.445", "set tv 0.096", "set eps 0.704"};
    EXPECT_LE(worst_tracking_pct(sets, 5, 2.957, 40), 1.0);
}
