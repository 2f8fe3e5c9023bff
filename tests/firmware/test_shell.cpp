// The UART shell: every command, every kind of bad input, and a flood of random bytes during control.
#include <gtest/gtest.h>

#include <random>

#include "firmware_board.hpp"

using namespace fwtest;

TEST(FirmwareShell, EveryCommandAnswers) {
    FirmwareBoard f;
    EXPECT_EQ(f.ask("help").substr(0, 12), "ok help vers");
    EXPECT_EQ(f.ask("version"), "ok pscontrol 0.1.0");
    EXPECT_EQ(f.ask("status").substr(0, 17), "ok mode=auto w=0 ");
    EXPECT_EQ(f.ask("get"), "ok algo=ps mode=auto kr=1.000 ti=0.500 td=0.000 tv=0.110 eps=1.000 w=0.000 "
                            "m=0.000 wsrc=uart");
    EXPECT_EQ(f.ask("get kr"), "ok kr=1.000");
    EXPECT_EQ(f.ask("set kr 1.5"), "ok kr=1.500");
    EXPECT_EQ(f.ask("set algo bilinear-pi"), "ok algo=bilinear-pi");
    EXPECT_EQ(f.ask("mode manual"), "ok mode=manual");
    EXPECT_EQ(f.ask("mode auto"), "ok mode=auto");
    EXPECT_EQ(f.ask("save", 1.0).substr(0, 14), "ok saved slot=");
    EXPECT_EQ(f.ask("defaults"), "ok defaults");
    EXPECT_EQ(f.ask("get kr"), "ok kr=1.000");
    EXPECT_EQ(f.ask("load").substr(0, 15), "ok loaded slot=");
    EXPECT_EQ(f.ask("get kr"), "ok kr=1.500");
    EXPECT_EQ(f.ask("log every 5"), "ok log every=5");
    EXPECT_EQ(f.ask("log off"), "ok log every=0");
    EXPECT_EQ(f.ask("events").substr(0, 10), "ok events=");
    f.run_until(f.board.sim().time() + 0.5);
    bool listed = false;
    for (const auto& l : f.lines) listed = listed || l.rfind("ev seq=", 0) == 0;
    EXPECT_TRUE(listed);
    EXPECT_EQ(f.ask("boot").substr(0, 3), "err");
}

TEST(FirmwareShell, BadInputGetsErrAndChangesNothing) {
    FirmwareBoard f;
    const std::string before = f.ask("get");
    static const std::string overlong(70, 'x');
    const std::pair<const char*, const char*> cases[] = {
        {"set kr abc", "err bad number"},
        {"set kr 1.2345", "err bad number"},
        {"set kr -1", "err bad number"},
        {"set kr 31", "err out of range"},
        {"set tv 0", "err out of range"},
        {"set w 5.5", "err out of range"},
        {"set kr 30", "err gain too high for fixed point"},
        {"set nosuch 1", "err unknown parameter"},
        {"set kr", "err missing argument"},
        {"set", "err missing argument"},
        {"set kr 1 2", "err too many arguments"},
        {"get nosuch", "err unknown parameter"},
        {"mode fast", "err unknown choice"},
        {"set algo pid", "err unknown choice"},
        {"log every 0", "err bad count (1..10000)"},
        {"log sideways", "err expected on, off or every N"},
        {"frobnicate", "err unknown command"},
        {"status now", "err too many arguments"},
        {overlong.c_str(), "err line too long"},
        {"set kr \x01" "1", "err bad character"},
    };
    for (const auto& c : cases) EXPECT_EQ(f.ask(c.first), c.second) << c.first;
    EXPECT_EQ(f.ask("get"), before);
}

TEST(FirmwareShell, FloodOfRandomBytesDuringControlChangesNothing) {
    FirmwareBoard f;
    EXPECT_EQ(f.ask("set w 3"), "ok w=3.000");
    f.run_until(4.0);
    const std::string before = f.ask("get");
    std::mt19937 rng(99);
    std::string junk;
    for (int i = 0; i < 3000; ++i) {
        const char c = char(rng() % 256);
        junk += (rng() % 40 == 0) ? '\n' : (c == '\n' || c == '\r' ? 'x' : c);
    }
    const double t0 = f.board.sim().time();
    f.board.uart().send(junk, t0);  // ~0.8 s of line-rate garbage
    f.run_until(t0 + 2.5);
    f.ask("");  // end the garbage's last line (its reply is an err)
    const auto tr = f.board.trace(0.001);
    double worst = 0;
    for (const auto& r : tr)
        if (r.t_s >= t0) worst = std::max(worst, std::fabs(r.y_V - 3.0));
    EXPECT_LT(worst, 0.03);  // control kept within 1 % of the range
    EXPECT_EQ(f.ask("get"), before);
    const std::string st = f.ask("status");
    EXPECT_NE(st.find("mode=auto"), std::string::npos) << st;
}
