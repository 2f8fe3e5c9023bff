// pssim's LCD options (--lcd, --lcd-trace, --lcd-png, --lcd-png-at) and the --pty key map, with the
// LCD probe image (tests/sim/firmware/lcd_probe.cpp).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"

namespace {

testsupport::CommandResult pssim(const std::string& args) {
    return testsupport::run_command(std::string(PSSIM_BIN) + " --firmware " + LCD_PROBE_ELF + " " + args);
}

std::string tmp(const std::string& tag) { return "/tmp/pssim-lcd-" + tag + "-" + std::to_string(getpid()); }

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
}

// The probe writes "hello png" on row 0 at 0.15 s; the run ends at 0.3 s.
std::string scenario() {
    static const std::string f = [] {
        const std::string p = tmp("scenario.txt");
        std::ofstream(p) << "0.15 uart lcd 0 hello png\n0.3 end\n";
        return p;
    }();
    return "--scenario " + f;
}

uint32_t be32(const std::string& s, size_t at) {
    return uint32_t(uint8_t(s[at])) << 24 | uint32_t(uint8_t(s[at + 1])) << 16 | uint32_t(uint8_t(s[at + 2])) << 8 |
           uint8_t(s[at + 3]);
}

}  // namespace

TEST(LcdCli, PngIsAValidPictureOfTheScreen) {
    const std::string png = tmp("final.png");
    const auto r = pssim(scenario() + " --lcd-png " + png);
    ASSERT_EQ(r.status, 0) << r.out;
    const std::string f = slurp(png);
    ASSERT_GT(f.size(), 33u);
    EXPECT_EQ(f.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(f.substr(12, 4), "IHDR");
    EXPECT_EQ(be32(f, 16), 412u);  // 16 cells of 6 dots x 4 px, less a gap, 16 px margins
    EXPECT_EQ(be32(f, 20), 100u);  // 2 rows of 9 dots
    EXPECT_EQ(f.substr(f.size() - 8, 4), "IEND");
    std::remove(png.c_str());
}

TEST(LcdCli, PngAtATimeShowsThatScreen) {
    const std::string early = tmp("early.png"), late = tmp("late.png"), final_ = tmp("final2.png");
    ASSERT_EQ(pssim(scenario() + " --lcd-png " + early + " --lcd-png-at 0.1").status, 0);
    ASSERT_EQ(pssim(scenario() + " --lcd-png " + late + " --lcd-png-at 0.25").status, 0);
    ASSERT_EQ(pssim(scenario() + " --lcd-png " + final_).status, 0);
    EXPECT_NE(slurp(early), slurp(final_));  // before "hello png"
    EXPECT_EQ(slurp(late), slurp(final_));
    for (const auto& f : {early, late, final_}) std::remove(f.c_str());
}

TEST(LcdCli, TraceAndPrintHaveTheTimeStampedDdramText) {
    const std::string trace = tmp("trace.txt");
    const auto r = pssim(scenario() + " --lcd --lcd-trace " + trace);
    ASSERT_EQ(r.status, 0) << r.out;
    const auto lines = lines_of(slurp(trace));
    ASSERT_EQ(lines.size(), 2u) << slurp(trace);  // the boot screen, then "hello png"
    EXPECT_EQ(lines[0].substr(lines[0].find(' ')), " |lcd probe       |keys=0000       |");
    EXPECT_EQ(lines[1].substr(lines[1].find(' ')), " |hello png       |keys=0000       |");
    const double t0 = std::stod(lines[0].substr(2)), t1 = std::stod(lines[1].substr(2));
    EXPECT_GT(t0, 0.015);  // the probe waits 20 ms after power-on
    EXPECT_LT(t0, 0.1);
    EXPECT_GT(t1, 0.15);
    EXPECT_LT(t1, 0.17);
    for (const auto& l : lines) EXPECT_NE(r.out.find(l + "\n"), std::string::npos) << r.out;  // --lcd: the same
    EXPECT_EQ(r.out.find("hd44780"), std::string::npos) << r.out;  // the part's chatter is not shown
    std::remove(trace.c_str());
}

TEST(LcdCli, BadPngTimeIsRefusedBeforeAnythingRuns) {
    const std::string png = tmp("never.png");
    struct Case { std::string args, says; };
    const std::vector<Case> cases{
        {"--lcd-png " + png + " --lcd-png-at -1", "--lcd-png-at -1: expected a time in simulated seconds, >= 0"},
        {"--lcd-png " + png + " --lcd-png-at soon", "--lcd-png-at soon: expected a time"},
        {"--lcd-png " + png + " --lcd-png-at nan", "--lcd-png-at nan: expected a time"},
        {"--lcd-png " + png + " --lcd-png-at 5", "--lcd-png-at 5: after the end of the run (0.3 s)"},
        {"--lcd-png-at 0.1", "give --lcd-png too"},
    };
    for (const auto& c : cases) {
        const auto r = pssim(scenario() + " " + c.args);
        EXPECT_EQ(r.status, 2) << c.args << ": " << r.out;
        EXPECT_NE(r.out.find(c.says), std::string::npos) << c.args << ": " << r.out;
        EXPECT_NE(access(png.c_str(), F_OK), 0) << c.args;
    }
    const auto r = pssim(scenario() + " --duration 6 --lcd-png " + png + " --lcd-png-at 5");  // --duration decides
    EXPECT_EQ(r.status, 0) << r.out;
    std::remove(png.c_str());
}

TEST(LcdCli, HelpNamesTheKeyMap) {
    const auto r = testsupport::run_command(std::string(PSSIM_BIN) + " --help");
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("1 2 3 4 press the buttons S1 S2 S3 S4"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--lcd-png-at"), std::string::npos);
}

TEST(LcdCli, KeysOnThePtyRunPressTheButtons) {
    const std::string trace = tmp("keys.txt"), link = tmp("pty");
    // '2' taps S2 about 0.2 s into the run (real time), then stdin ends; the probe shows its buttons on row 1
    const auto r = testsupport::run_command("(sleep 0.2; printf 2) | " + std::string(PSSIM_BIN) + " --firmware " +
                                            LCD_PROBE_ELF + " --pty " + link + " --speed 1 --duration 0.7 --lcd-trace " + trace);
    ASSERT_EQ(r.status, 0) << r.out;
    const auto lines = lines_of(slurp(trace));
    std::vector<std::string> rows;
    for (const auto& l : lines) rows.push_back(l.substr(l.find(' ')));
    const std::vector<std::string> expected{" |lcd probe       |keys=0000       |", " |lcd probe       |keys=0100       |",
                                            " |lcd probe       |keys=0000       |"};
    ASSERT_EQ(rows, expected) << slurp(trace);
    const double down = std::stod(lines[1].substr(2)), up = std::stod(lines[2].substr(2));
    EXPECT_NEAR(up - down, 0.15, 0.025);  // a tap is 0.15 simulated s; each edge is seen at the probe's next 10 ms scan
    std::remove(trace.c_str());
}

TEST(LcdCli, KeysOnATerminalNeedNoEnterAndItsModeIsRestored) {
    const std::string trace = tmp("tty.txt"), link = tmp("tty-pty");
    // script(1) runs pssim on a terminal of its own (the keys typed into it come from the pipe): a '3'
    // without Enter presses S3, and after pssim the terminal is canonical with echo again
    const std::string inner = std::string(PSSIM_BIN) + " --firmware " + LCD_PROBE_ELF + " --pty " + link +
                              " --speed 1 --duration 0.8 --lcd-trace " + trace + " >/dev/null; stty -a";
    const auto r = testsupport::run_command("(sleep 0.3; printf 3; sleep 1.5) | timeout 30 script -qec '" + inner + "' /dev/null");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_NE(r.out.find(" icanon"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(" echo "), std::string::npos) << r.out;
    const std::string t = slurp(trace);
    EXPECT_NE(t.find("|keys=0010       |"), std::string::npos) << t;
    std::remove(trace.c_str());
}

// docs/panel.md shows what `pssim --lcd` prints for the panel's walk (simavr_harness/scenarios/panel-tour.txt)
// on the image with the panel: every "t=..." line it quotes must be one pssim prints, so the page cannot
// drift from the firmware. (The ATmega88 product image, as the page's commands.)
TEST(LcdCli, PanelDocsQuoteWhatTheTourPrints) {
    const std::string src = PSC_SOURCE_DIR;
    const auto r = testsupport::run_command(std::string(PSSIM_BIN) + " --firmware " + FW_DIR +
                                            "/pscontrol.elf --scenario " + src +
                                            "/simavr_harness/scenarios/panel-tour.txt --lcd");
    ASSERT_EQ(r.status, 0) << r.out;
    std::vector<std::string> quoted;
    for (const std::string& l : lines_of(slurp(src + "/docs/panel.md")))
        if (l.rfind("    t=", 0) == 0) quoted.push_back(l.substr(4));
    ASSERT_GE(quoted.size(), 4u) << "docs/panel.md quotes the tour's trace";
    const std::vector<std::string> printed = lines_of(r.out);
    for (const std::string& q : quoted)
        EXPECT_NE(std::find(printed.begin(), printed.end(), q), printed.end()) << "docs/panel.md quotes '" << q
                                                                              << "', pssim printed:\n" << r.out;
}
