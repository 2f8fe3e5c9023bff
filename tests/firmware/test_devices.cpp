// The same application sources built for each pin-compatible part (build/fw/pscontrol-<mcu>.elf), in
// the fig12 closed loop against the host reference of the discrete law (as FirmwareClosedLoop does for
// the product image), each in the simulated core the image was linked for.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "firmware_board.hpp"

namespace {

class Fig12On : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(Fig12On, AgreesWithTheHostReferenceOnItsOwnCore) {
    const std::string mcu = GetParam();
    pssim::Board b(pssim::BoardOptions{std::string(FW_DIR) + "/pscontrol-" + mcu + ".elf", "", "", true, ""});
    ASSERT_EQ(b.sim().device().mcu, mcu);  // the core the ELF names (resolve_mcu), with its SRAM
    b.start();
    const auto r = pssim::run_scenario(b, pssim::preset_scenario("fig12"), 9.5);
    EXPECT_EQ(r.strict_failure, "");
    EXPECT_FALSE(r.avr_stopped);
    ASSERT_EQ(r.steps.size(), 2u);
    psdesign::LoopConfig c;  // fig12: eps = 1, K_R = 1, T_v = 0.11 s, 0 -> 3 V
    c.eps = 1.0;
    c.kp = 1.0;
    c.tv = 0.11;
    c.setpoints = {{0.0, 3.0}};
    c.duration = 4.5;
    const auto ref =
        psdesign::step_metrics(psdesign::output_samples(psdesign::simulate_loop(c)), 0.0, 4.5, 0.0, 3.0);
    const auto& m = r.steps[0].m;
    EXPECT_NEAR(m.overshoot_pct, ref.overshoot_pct, 0.5);
    EXPECT_NEAR(m.rise_s, ref.rise_s, 0.02);
    EXPECT_NEAR(m.settling_2pct_s, ref.settling_2pct_s, 0.12);
    for (const auto& s : r.steps) {
        EXPECT_LT(std::fabs(s.m.ss_error), 5e-3);
        EXPECT_LT(s.m.ripple, 5e-3);
    }
    EXPECT_FALSE(b.sim().stack_report().overflowed);
    EXPECT_TRUE(b.sim().warnings().empty()) << b.sim().warnings().front();
}

INSTANTIATE_TEST_SUITE_P(Devices, Fig12On, ::testing::Values("atmega168", "atmega328p"),
                         [](const auto& info) { return std::string(info.param); });
