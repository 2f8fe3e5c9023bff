// The simulated LCD and buttons (pssim::Lcd, Board::set_button) with the LCD probe image
// (tests/sim/firmware/lcd_probe.cpp), and the scenario lines that press buttons.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "pssim/board.hpp"
#include "pssim/runner.hpp"
#include "pssim/scenario.hpp"
#include "scenario_error.hpp"

using namespace pssim;

namespace {

struct LcdProbe {
    Board board;
    std::vector<std::string> lines;
    struct Change { double t; std::string l0, l1; };
    std::vector<Change> changes;
    LcdProbe() : board(BoardOptions{LCD_PROBE_ELF, "", "", false}) {
        board.uart().on_line([this](double, const std::string& l) { lines.push_back(l); });
        board.lcd().on_change([this](double t, const std::string& a, const std::string& b) { changes.push_back({t, a, b}); });
        board.start();
        EXPECT_EQ(wait_line(0.2), "ok lcd_probe ready keys=0000");
        board.sim().run_for(0.02);  // the boot screen settles and is reported
    }
    std::string wait_line(double timeout) {
        const size_t n = lines.size();
        const double end = board.sim().time() + timeout;
        while (lines.size() == n && board.sim().time() < end)
            if (!board.sim().run_for(0.001)) break;
        return lines.size() > n ? lines.back() : "";
    }
    std::string ask(const std::string& cmd, double timeout = 0.5) {
        board.uart().send_line(cmd, board.sim().time());
        return wait_line(timeout);
    }
};

std::string padded(const std::string& s) { return s + std::string(16 - s.size(), ' '); }

}  // namespace

TEST(Lcd, ShowsWhatTheProbeWroteOnBothLines) {
    LcdProbe p;
    EXPECT_EQ(p.board.lcd().line(0), padded("lcd probe"));
    EXPECT_EQ(p.board.lcd().line(1), padded("keys=0000"));  // row 1 is DDRAM 0x40
    EXPECT_TRUE(p.board.lcd().display_on());
    ASSERT_EQ(p.ask("lcd 1 second line 0x40"), "ok");
    ASSERT_EQ(p.ask("lcd 0 0123456789ABCDEF"), "ok");
    EXPECT_EQ(p.board.lcd().text(), "0123456789ABCDEF\nsecond line 0x40");
    EXPECT_TRUE(p.board.lcd().faults().empty()) << p.board.lcd().faults().front();
    EXPECT_GT(p.board.lcd().bytes_written(), 60u);
}

TEST(Lcd, RowZeroContinuesInRowOneAfter40Characters) {
    LcdProbe p;
    const std::string forty = "0123456789abcdefghijklmnopqrstuvwxyzABCD";  // DDRAM 0x00..0x27
    ASSERT_EQ(p.ask("lcd 0 " + forty + "XY"), "ok");
    EXPECT_EQ(p.board.lcd().line(0), forty.substr(0, 16));
    EXPECT_EQ(p.board.lcd().line(1), "XYys=0000       ");  // 0x28 is 0x40 on a 2-line display
}

TEST(Lcd, AddressCounterMovesAsOnTheChip) {
    LcdProbe p;
    ASSERT_EQ(p.ask("lcd 0 abcdef"), "ok");
    ASSERT_EQ(p.ask("cmd 1"), "ok");  // clear: spaces, address 0, increment
    ASSERT_EQ(p.ask("put XY"), "ok");
    EXPECT_EQ(p.board.lcd().text(), padded("XY") + "\n" + padded(""));
    ASSERT_EQ(p.ask("cmd 4"), "ok");       // entry mode: decrement
    ASSERT_EQ(p.ask("cmd 133"), "ok");     // address 0x05
    ASSERT_EQ(p.ask("put cba"), "ok");     // 0x05, 0x04, 0x03
    EXPECT_EQ(p.board.lcd().line(0), padded("XY abc"));
    ASSERT_EQ(p.ask("cmd 192"), "ok");     // address 0x40
    ASSERT_EQ(p.ask("put 12"), "ok");      // '1' at 0x40, then 0x27 (end of row 0's memory)
    ASSERT_EQ(p.ask("cmd 6"), "ok");       // increment again
    ASSERT_EQ(p.ask("put 3"), "ok");       // at 0x26
    ASSERT_EQ(p.ask("put 45"), "ok");      // 0x27 is followed by 0x40
    EXPECT_EQ(p.board.lcd().line(1), padded("5"));
    ASSERT_EQ(p.ask("cmd 2"), "ok");       // home: address 0
    ASSERT_EQ(p.ask("put h"), "ok");
    EXPECT_EQ(p.board.lcd().line(0), padded("hY abc"));
    EXPECT_TRUE(p.board.lcd().faults().empty()) << p.board.lcd().faults().front();
}

TEST(Lcd, CustomCharactersAreRefusedWithoutHarmingTheText) {
    LcdProbe p;
    const std::string before = p.board.lcd().text();
    ASSERT_EQ(p.ask("cmd 64"), "ok");            // CGRAM address 0
    ASSERT_EQ(p.ask("put ABCDEFGHIJKLMNOPQRSTUVWXYZ"), "ok");  // > 16 bytes of glyph rows
    EXPECT_EQ(p.board.lcd().text(), before);
    ASSERT_EQ(p.board.lcd().faults().size(), 1u);
    EXPECT_NE(p.board.lcd().faults()[0].find("CGRAM"), std::string::npos);
    ASSERT_EQ(p.ask("lcd 1 row one"), "ok");     // back in DDRAM
    EXPECT_EQ(p.board.lcd().line(1), padded("row one00"));
}

TEST(Lcd, ReportsEachSettledScreenOnceWithItsTime) {
    LcdProbe p;
    ASSERT_FALSE(p.changes.empty());
    EXPECT_EQ(p.changes.back().l0, padded("lcd probe"));
    EXPECT_EQ(p.changes.back().l1, padded("keys=0000"));
    const size_t before = p.changes.size();
    const double sent = p.board.sim().time();
    ASSERT_EQ(p.ask("lcd 0 hello"), "ok");
    p.board.sim().run_for(0.05);
    ASSERT_EQ(p.changes.size(), before + 1);  // 6 bytes written, one report
    EXPECT_EQ(p.changes.back().l0, padded("hellorobe"));
    EXPECT_GT(p.changes.back().t, sent);
    EXPECT_LT(p.changes.back().t, sent + 0.01);
    ASSERT_EQ(p.ask("lcd 0 hello"), "ok");  // the same text again: no change to report
    p.board.sim().run_for(0.05);
    EXPECT_EQ(p.changes.size(), before + 1);
}

TEST(Lcd, LatchesTheDataAsEFalls) {
    LcdProbe p;
    ASSERT_EQ(p.ask("late data after E"), "ok");
    EXPECT_EQ(p.board.lcd().line(0), padded("data after E"));
    EXPECT_TRUE(p.board.lcd().faults().empty());
}

TEST(Lcd, SeesTimingFaultsTheRealChipWouldNot) {
    LcdProbe p;
    ASSERT_TRUE(p.board.lcd().faults().empty());
    ASSERT_EQ(p.ask("fast"), "ok");
    ASSERT_FALSE(p.board.lcd().faults().empty());
    EXPECT_NE(p.board.lcd().faults().front().find("while busy"), std::string::npos) << p.board.lcd().faults().front();
}

TEST(Lcd, PowerCycleBlanksAndTheFirmwareWritesItAgain) {
    LcdProbe p;
    ASSERT_EQ(p.ask("lcd 0 before"), "ok");
    p.board.power_cycle();
    EXPECT_EQ(p.board.lcd().text(), padded("") + "\n" + padded(""));
    EXPECT_FALSE(p.board.lcd().display_on());
    EXPECT_EQ(p.wait_line(0.2), "ok lcd_probe ready keys=0000");
    EXPECT_EQ(p.board.lcd().line(0), padded("lcd probe"));
    EXPECT_TRUE(p.board.lcd().faults().empty());
}

TEST(Buttons, PressedReadsLowReleasedReadsHigh) {
    LcdProbe p;
    EXPECT_EQ(p.ask("keys"), "keys=0000");
    p.board.set_button(1, true);  // S2
    EXPECT_TRUE(p.board.button(1));
    EXPECT_EQ(p.ask("keys"), "keys=0100");
    p.board.set_button(3, true);  // S4
    EXPECT_EQ(p.ask("keys"), "keys=0101");
    p.board.set_button(1, false);
    EXPECT_EQ(p.ask("keys"), "keys=0001");
    p.board.set_button(3, false);
    EXPECT_EQ(p.ask("keys"), "keys=0000");
    for (int n = 0; n < 4; ++n) {
        p.board.set_button(n, true);
        EXPECT_EQ(p.ask("keys"), std::string("keys=") + (n == 0 ? "1000" : n == 1 ? "0100" : n == 2 ? "0010" : "0001"));
        p.board.set_button(n, false);
    }
    EXPECT_THROW(p.board.set_button(4, true), std::out_of_range);
}

TEST(Buttons, PressWhileThePinIsAnInputReadsAtOnce) {
    LcdProbe p;
    p.board.sim().run_for(0.02);   // the probe idles with PC0..PC3 as inputs, pull-ups on
    p.board.set_button(2, true);   // S3, between two scans
    p.board.sim().run_for(0.03);   // the 10 ms scan shows it on line 1
    EXPECT_EQ(p.board.lcd().line(1), padded("keys=0010"));
    p.board.set_button(2, false);
    p.board.sim().run_for(0.03);
    EXPECT_EQ(p.board.lcd().line(1), padded("keys=0000"));
}

TEST(Buttons, ReleasedReadsHighAfterAPowerCycle) {
    LcdProbe p;  // its last reads left the lines at 1 (pull-ups): the state simavr's pin IRQs keep over a reset
    p.board.set_button(0, true);
    EXPECT_EQ(p.ask("keys"), "keys=1000");
    p.board.power_cycle();
    EXPECT_EQ(p.wait_line(0.2), "ok lcd_probe ready keys=1000");  // held through the power cycle
    EXPECT_EQ(p.ask("keys"), "keys=1000");
    p.board.set_button(0, false);
    EXPECT_EQ(p.ask("keys"), "keys=0000");
    p.board.power_cycle();
    EXPECT_EQ(p.wait_line(0.2), "ok lcd_probe ready keys=0000");  // read before the LCD is written
    p.board.sim().external_reset();
    EXPECT_EQ(p.wait_line(0.2), "ok lcd_probe ready keys=0000");
}

TEST(Buttons, PressedButtonsDoNotDisturbTheLcdWrites) {
    LcdProbe p;
    const std::string text = "ABCDEFGHIJKLMNOP";  // every D4..D7 pattern, high and low nibbles
    p.board.set_button(0, true);
    p.board.set_button(3, true);
    ASSERT_EQ(p.ask("spam 3 " + text), "ok");
    EXPECT_EQ(p.board.lcd().line(0), text);
    // and buttons changing in the middle of the writes
    p.board.uart().send_line("spam 20 " + text, p.board.sim().time());
    for (int i = 0; i < 40; ++i) {
        p.board.sim().run_for(0.0003);
        p.board.set_button(i % 4, (i / 4) % 2 == 0);
    }
    EXPECT_EQ(p.wait_line(1.0), "ok");
    EXPECT_EQ(p.board.lcd().line(0), text);
    EXPECT_TRUE(p.board.lcd().faults().empty());
}

TEST(Buttons, ScenarioPressAndHoldLinesDriveThem) {
    LcdProbe p;
    const Scenario sc = parse_scenario_text(
        "0.30 press S2\n0.50 hold S4 0.3\n0.60 press S1 0.05\n0.9 button 2 press\n1.0 button 2 release\n1.2 end\n", "s.txt");
    std::vector<std::pair<double, std::string>> seen;
    p.board.lcd().on_change([&seen](double t, const std::string&, const std::string& l1) { seen.push_back({t, l1}); });
    run_scenario(p.board, sc, 0);
    std::vector<std::string> screens;
    for (const auto& s : seen) screens.push_back(s.second.substr(0, 9));
    const std::vector<std::string> expected{"keys=0100", "keys=0000", "keys=0001", "keys=1001",
                                            "keys=0001", "keys=0000", "keys=0010", "keys=0000"};
    EXPECT_EQ(screens, expected);
    ASSERT_EQ(seen.size(), expected.size());
    EXPECT_NEAR(seen[0].first, 0.30, 0.012);  // the probe scans every 10 ms
    EXPECT_NEAR(seen[1].first, 0.40, 0.012);  // default press 0.1 s
    EXPECT_NEAR(seen[5].first, 0.80, 0.012);  // hold 0.3 s
}

TEST(Scenario, PressAndHoldLines) {
    const Scenario sc = parse_scenario_text("2.0 press S2 0.15\n1.0 hold S3 1.2\n3 press S1\n", "s.txt");
    ASSERT_EQ(sc.events.size(), 6u);
    // sorted: hold S3 at 1.0, press S2 at 2.0, S3 released at 2.2, S2 released at 2.15, S1 at 3 / 3.1
    EXPECT_EQ(sc.events[0].kind, Event::Kind::button_press);
    EXPECT_EQ(sc.events[0].channel, 2);
    EXPECT_DOUBLE_EQ(sc.events[0].t, 1.0);
    EXPECT_EQ(sc.events[1].channel, 1);
    EXPECT_DOUBLE_EQ(sc.events[1].t, 2.0);
    EXPECT_EQ(sc.events[2].kind, Event::Kind::button_release);
    EXPECT_EQ(sc.events[2].channel, 1);
    EXPECT_DOUBLE_EQ(sc.events[2].t, 2.15);
    EXPECT_EQ(sc.events[3].channel, 2);
    EXPECT_DOUBLE_EQ(sc.events[3].t, 2.2);
    EXPECT_EQ(sc.events[5].kind, Event::Kind::button_release);
    EXPECT_EQ(sc.events[5].channel, 0);
    EXPECT_DOUBLE_EQ(sc.events[5].t, 3.1);  // the default press is 0.1 s
    EXPECT_EQ(sc.events[5].where, "s.txt:3");
}

TEST(Scenario, PressAndHoldErrorsNameTheFileAndLine) {
    EXPECT_EQ(scenario_error("0.5 end\n1 press S5\n"), "s.txt:2: button 'S5' is not one of S1..S4");
    EXPECT_EQ(scenario_error("1 press 2\n"), "s.txt:1: button '2' is not one of S1..S4");
    EXPECT_EQ(scenario_error("1 press s2\n"), "s.txt:1: button 's2' is not one of S1..S4");
    EXPECT_EQ(scenario_error("1 hold S3\n"), "s.txt:1: 'hold' takes a button S1..S4 and a duration in s");
    EXPECT_EQ(scenario_error("1 press\n"),
              "s.txt:1: 'press' takes a button S1..S4 and an optional duration in s (default 0.1)");
    EXPECT_EQ(scenario_error("1 press S1 0.1 0.2\n").substr(0, 8), "s.txt:1:");
    EXPECT_EQ(scenario_error("1 hold S3 0\n"), "s.txt:1: the duration must be positive");
    EXPECT_EQ(scenario_error("1 hold S3 long\n"), "s.txt:1: duration 'long' is not a number");
    EXPECT_EQ(scenario_error("1 press S1 0.05\n2 hold S4 1\n"), "no error");
}
