// `psctl design zn|rc --json` end to end: the numbers a user sees are the papers' numbers.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "run_command.hpp"
#include <string>

namespace {

using Result = testsupport::CommandResult;

// stdout only: the JSON tests parse what psctl printed there
Result run(const std::string& args) { return testsupport::run_command(std::string(PSCTL_BIN) + " " + args, false); }

}  // namespace

TEST(PsctlDesignCli, ZnJsonReproducesBengtssonTable2) {
    const Result r = run("design zn --gain 0.0071715 --deadtime 9 --timeconst 100 --ts 4.4 --json");
    ASSERT_EQ(r.status, 0);
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["pi"]["kp"].get<double>(), 1394.4, 0.5);
    EXPECT_NEAR(j["pi"]["ti_s"].get<double>(), 27.0, 1e-9);
    EXPECT_NEAR(j["pid"]["td_s"].get<double>(), 4.5, 1e-9);
    EXPECT_NEAR(j["euler_pi"]["ki"].get<double>(), 227, 227 * 0.005);
    EXPECT_NEAR(j["bilinear_pid"]["b1"].get<double>(), -7154, 7154 * 0.005);
}

TEST(PsctlDesignCli, RcJsonReproducesChamrazSection3) {
    const Result r = run("design rc --timeconst 0.5 --vref 5 --adc-bits 10 --tw 0.5 --json");
    ASSERT_EQ(r.status, 0);
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["sampling"]["a_shannon_s"].get<double>(), 1.57, 0.005);
    EXPECT_NEAR(j["sampling"]["b_empirical_min_s"].get<double>(), 0.05, 1e-9);
    EXPECT_NEAR(j["sampling"]["d_amplitude_s"].get<double>(), 0.5e-3, 0.5e-3 * 0.03);
    EXPECT_NEAR(j["sampling"]["e_dynamics_s"].get<double>(), 0.11, 1e-9);
    EXPECT_NEAR(j["pwm"]["top_suppress_10x_s"].get<double>(), 0.31, 0.31 * 0.02);
    EXPECT_NEAR(j["pwm"]["ripple_paper_V"].get<double>(), 0.077, 0.077 * 0.02);
    EXPECT_NEAR(j["pwm"]["top_lsb_half_paper_s"].get<double>(), 2e-3, 2e-3 * 0.03);
}

TEST(PsctlDesignCli, HumanReadableByDefault) {
    const Result r = run("design rc");
    ASSERT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("Shannon"), std::string::npos);
    EXPECT_EQ(r.out.find('{'), std::string::npos);
}

TEST(PsctlDesignCli, BadInputIsAnErrorWithNonZeroStatus) {
    EXPECT_NE(run("design zn --gain 1").status, 0);                                    // missing options
    EXPECT_NE(run("design zn --gain 0 --deadtime 9 --timeconst 100 --ts 4.4").status, 0);  // K = 0
    EXPECT_NE(run("design rc --timeconst -1").status, 0);
    EXPECT_NE(run("design rc --adc-bits abc").status, 0);
    EXPECT_NE(run("design nosuch").status, 0);
}
