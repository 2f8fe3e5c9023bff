// The operator panel (docs/firmware.md, "The operator panel") on the simulated board's LCD and buttons:
// the dashboard against the data lines, the mode switch, parameter editing, refusals, saving, the shell
// and the panel editing the same state, a held button's acceleration, and a held button while the loop
// runs. On the image FW_PANEL_MCU names (tests/firmware/CMakeLists.txt): the ATmega88 product's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "firmware_board.hpp"

using namespace fwtest;

namespace {
const std::string kPanelImage = std::string(FW_DIR) + "/pscontrol-" + FW_PANEL_MCU + ".elf";

struct Panel : FirmwareBoard {
    explicit Panel(const std::string& eeprom = "") : FirmwareBoard(eeprom, kPanelImage.c_str(), "", FW_PANEL_MCU) {}
    double now() { return board.sim().time(); }
    void run_for(double s) { run_until(now() + s); }
    // A press of S(n+1) (0..3) as a finger makes it: held for `held` s, then released long enough to be
    // debounced (20 ms) before the next one.
    void press(int n, double held = 0.08) {
        board.set_button(n, true);
        run_for(held);
        board.set_button(n, false);
        run_for(0.05);
    }
    void menu(int times = 1) {
        for (int i = 0; i < times; ++i) press(0);
    }
    std::string line(int row) { return board.lcd().line(row); }
};

// The screens' places in MENU order (docs/firmware.md, "The operator panel")
enum Screen { kDash = 0, kW, kKr, kTi, kTd, kTv, kEps, kAlgo, kMode, kM, kSave };

// One data line's label:value pairs ("n:12,w:3000,y:2998,...").
struct DataLine {
    long n = -1, w = 0, y = 0, m = 0, mode = 0;
};
bool parse_data(const std::string& l, DataLine& d) {
    if (l.rfind("n:", 0) != 0) return false;
    std::istringstream s(l);
    std::string item;
    while (std::getline(s, item, ',')) {
        const auto c = item.find(':');
        if (c == std::string::npos) return false;
        const std::string k = item.substr(0, c);
        const long v = std::strtol(item.c_str() + c + 1, nullptr, 10);
        if (k == "n") d.n = v;
        else if (k == "w") d.w = v;
        else if (k == "y") d.y = v;
        else if (k == "m") d.m = v;
        else if (k == "mode") d.mode = v;
    }
    return d.n >= 0;
}
std::vector<DataLine> data_lines(const FirmwareBoard& f, size_t from = 0) {
    std::vector<DataLine> out;
    for (size_t i = from; i < f.lines.size(); ++i) {
        DataLine d;
        if (parse_data(f.lines[i], d)) out.push_back(d);
    }
    return out;
}
// "w3.000V" at the start of `s` -> 3000 (mV); -1 if it is not there
long volts_field(const std::string& s, char label) {
    if (s.size() < 7 || s[0] != label || s[6] != 'V' || s[2] != '.') return -1;
    return std::strtol(s.substr(1, 1).c_str(), nullptr, 10) * 1000 + std::strtol(s.substr(3, 3).c_str(), nullptr, 10);
}
// "ev SEQ SAMPLE KIND ARG" with this kind and arg
bool has_event(const std::vector<std::string>& ev, int kind, int arg) {
    for (const auto& l : ev) {
        std::istringstream s(l);
        std::string tag;
        long seq, n, k, a;
        if (s >> tag >> seq >> n >> k >> a && k == kind && a == arg) return true;
    }
    return false;
}
}  // namespace

TEST(FirmwarePanel, DashboardShowsTheLoopWithinOneLsb) {
    Panel p;
    EXPECT_EQ(p.ask("set w 3"), "ok w=3.000");
    EXPECT_EQ(p.ask("log on"), "ok log every=1");
    p.run_for(4.0);  // fig12's step has settled
    for (int k = 0; k < 5; ++k) {
        p.run_for(0.3);  // the dashboard is printed ~4 times a second
        const std::string l0 = p.line(0), l1 = p.line(1);
        ASSERT_EQ(l0.size(), 16u);
        const auto d = data_lines(p);
        ASSERT_FALSE(d.empty());
        // w, y and m of the latest steps, as their data lines give them (mV of the same counts): within 1
        // LSB (4.9 mV). (w is the setpoint in counts, 3.000 V -> 614 counts -> 2.998 V, as in the data line.)
        const long w = volts_field(l0, 'w'), y = volts_field(l0.substr(8), 'y'), m = volts_field(l1, 'm');
        EXPECT_LE(std::labs(w - 3000), 5) << l0;
        bool w_seen = false, y_seen = false, m_seen = false;
        for (size_t i = d.size() >= 4 ? d.size() - 4 : 0; i < d.size(); ++i) {
            w_seen |= std::labs(d[i].w - w) <= 5;
            y_seen |= std::labs(d[i].y - y) <= 5;
            m_seen |= std::labs(d[i].m - m) <= 5;
        }
        EXPECT_TRUE(w_seen) << l0 << " / data w=" << d.back().w;
        EXPECT_TRUE(y_seen) << l0 << " / data y=" << d.back().y;
        EXPECT_TRUE(m_seen) << l1 << " / data m=" << d.back().m;
        EXPECT_EQ(l1.substr(7, 5), " AUTO") << l1;
    }
    EXPECT_TRUE(p.board.lcd().faults().empty()) << p.board.lcd().faults().front();
    // no button pressed: the lines read high (the pull-ups), nothing acted: still the dashboard, no change
    for (const auto& l : p.event_lines()) EXPECT_EQ(std::stol(l.substr(l.rfind(' ') + 1)) & 0x80, 0) << l;
    fwtest::expect_ram_budget(p.board, "panel, 5.5 s of fig12");  // the panel's RAM within the ATmega88's budget
}

TEST(FirmwarePanel, ModeSwitchFromThePanelIsBumpless) {
    Panel p;
    EXPECT_EQ(p.ask("set w 3"), "ok w=3.000");
    EXPECT_EQ(p.ask("log on"), "ok log every=1");
    p.run_for(4.0);
    const auto before = data_lines(p);
    ASSERT_FALSE(before.empty());
    EXPECT_EQ(before.back().mode, 1);
    const size_t from = p.lines.size();
    p.press(3);  // S4 on the dashboard: manual
    p.run_for(0.5);
    EXPECT_EQ(p.ask("get mode"), "ok mode=manual");
    EXPECT_EQ(p.line(1).substr(7, 4), " MAN") << p.line(1);
    // the output holds where automatic left it: no step in u across the switch
    auto d = data_lines(p, from);
    ASSERT_GT(d.size(), 4u);
    d.insert(d.begin(), before.back());  // the last automatic step
    long jump = 0;
    for (size_t i = 1; i < d.size(); ++i) jump = std::max(jump, std::labs(d[i].m - d[i - 1].m));
    EXPECT_LE(jump, 10) << "mV between two steps";
    EXPECT_EQ(d.back().mode, 0);
    // in manual PLUS moves m (from the panel: source bit in the events)
    const long m0 = d.back().m;
    p.press(2);
    p.run_for(0.3);
    const auto d2 = data_lines(p);
    EXPECT_GE(d2.back().m, m0);
    p.press(3);  // back to automatic
    p.run_for(0.3);
    EXPECT_EQ(p.ask("get mode"), "ok mode=auto");
    const auto ev = p.event_lines();
    EXPECT_TRUE(has_event(ev, 6, 0x80));      // mode-manual, source: panel
    EXPECT_TRUE(has_event(ev, 7, 0x80 | 8));  // param m, source: panel
    EXPECT_TRUE(has_event(ev, 5, 0x80));      // mode-auto, source: panel
}

TEST(FirmwarePanel, EditSaveAndPowerCycleRestore) {
    const std::string file = testing::TempDir() + "pscontrol_panel_save.eep";
    std::remove(file.c_str());
    Panel p(file);
    p.run_for(0.2);  // the LCD's power-on sequence (~60 ms) and a first print
    EXPECT_EQ(p.line(0).substr(0, 1), "w") << p.line(0);
    p.menu(kKr);
    EXPECT_EQ(p.line(0), "kr              ");
    EXPECT_EQ(p.line(1), "1.000           ");
    for (int i = 0; i < 3; ++i) p.press(2);  // PLUS x3: 0.001 each
    EXPECT_EQ(p.line(1), "1.003           ");
    EXPECT_EQ(p.ask("get kr"), "ok kr=1.003");  // a panel edit shows in get
    p.menu(kAlgo - kKr);
    EXPECT_EQ(p.line(0), "algo            ");
    p.press(2);  // the next choice
    EXPECT_EQ(p.line(1), "euler-pi        ");
    EXPECT_EQ(p.ask("get algo"), "ok algo=euler-pi");
    p.menu(kSave - kAlgo);
    EXPECT_EQ(p.line(0), "save?           ");
    EXPECT_EQ(p.line(1), "S4=yes          ");
    const size_t from = p.lines.size();
    p.press(3);
    p.run_for(0.3);  // written and verified (~0.1 s)
    EXPECT_EQ(p.line(1), "saved           ");
    for (size_t i = from; i < p.lines.size(); ++i)  // answered on the LCD, not on the UART
        EXPECT_EQ(p.lines[i].find("saved"), std::string::npos) << p.lines[i];
    const auto ev = p.event_lines();
    EXPECT_TRUE(has_event(ev, 8, 0x80) || has_event(ev, 8, 0x81));  // saved, source: panel
    EXPECT_TRUE(has_event(ev, 7, 0x80 | 2));                         // param kr, source: panel
    p.board.power_cycle();
    p.wait_reply(0.3);
    EXPECT_EQ(p.ask("get kr"), "ok kr=1.003");
    EXPECT_EQ(p.ask("get algo"), "ok algo=euler-pi");
    p.run_for(0.3);
    EXPECT_EQ(p.line(0).substr(0, 2), "w0") << p.line(0);  // the dashboard after the power cycle
    p.menu(kKr);
    EXPECT_EQ(p.line(1), "1.003           ");
    EXPECT_TRUE(p.board.lcd().faults().empty()) << p.board.lcd().faults().front();
    std::remove(file.c_str());
}

TEST(FirmwarePanel, RefusedValueStaysAndShowsErr) {
    Panel p;
    p.run_for(0.2);
    p.menu(kW);
    EXPECT_EQ(p.line(0), "w               ");
    EXPECT_EQ(p.line(1), "0.000           ");
    p.press(1);  // MINUS below w's range: refused as `set w -0.001` would be (out of range: err 2)
    EXPECT_EQ(p.line(1), "err 2           ");
    EXPECT_EQ(p.ask("get w"), "ok w=0.000");
    p.run_for(1.2);  // the message goes, the value stays
    EXPECT_EQ(p.line(1), "0.000           ");
    p.menu(kMode - kW);
    EXPECT_EQ(p.line(1), "auto            ");
    p.press(2);  // no choice after auto
    EXPECT_EQ(p.line(1), "err 2           ");
    EXPECT_EQ(p.ask("get mode"), "ok mode=auto");
    const auto ev = p.event_lines();
    for (const auto& l : ev) EXPECT_EQ(l.find(" 7 135"), std::string::npos) << l;  // no param w event
}

// The law's refusal, as the shell's: with K_R = 4 and T_v = 0.11 s, T_I = 8 ms is taken (the error
// clamped to 512 counts), 7 ms is in the table's range but the law's fixed point does not take it
// (K_I = 63: the clamp would have to be 256 counts, where K_R = 4 drives the output only 1024 counts;
// err 22, gain too high; coefficients.hpp). MINUS from 8 ms is refused by the panel with the shell's
// number, and the value stays.
TEST(FirmwarePanel, LawRefusalShowsTheShellsErr) {
    Panel p;
    ASSERT_EQ(p.ask("set kr 4"), "ok kr=4.000");
    ASSERT_EQ(p.ask("set ti 0.008"), "ok ti=0.008");
    const std::string shown = "0.008           ";
    p.menu(kTi);
    EXPECT_EQ(p.line(1), shown);
    const std::string why = p.ask("set ti 0.007");  // what the shell says to one less
    EXPECT_EQ(why.substr(0, 5), "err 2") << why;
    p.press(1);  // MINUS: one raw unit less, refused by the law
    EXPECT_EQ(p.line(1), why + std::string(16 - why.size(), ' '));
    EXPECT_EQ(p.ask("get ti"), "ok ti=0.008");
    p.run_for(1.2);
    EXPECT_EQ(p.line(1), shown);  // the message gone, the value as it was
}

TEST(FirmwarePanel, ShellAndPanelEditTheSameState) {
    Panel p;
    p.run_for(0.2);
    p.menu(kW);
    EXPECT_EQ(p.ask("set w 2.5"), "ok w=2.500");
    p.run_for(0.3);  // printed again within 0.25 s
    EXPECT_EQ(p.line(1), "2.500           ");
    p.press(1);
    EXPECT_EQ(p.line(1), "2.499           ");
    EXPECT_EQ(p.ask("get w"), "ok w=2.499");
    // a held PLUS repeats after 0.5 s, every 0.1 s (buttons read every 8 ms: the press 8..16 ms after the
    // finger, repeats 0.496 s after it, then every 0.104 s)
    p.press(2, 0.97);  // the press at ~0.016 s, repeats at ~0.51, 0.62, 0.72, 0.82, 0.93 s
    const std::string v = p.line(1);
    EXPECT_EQ(v, "2.505           ");
    EXPECT_EQ(p.ask("get w"), "ok w=" + v.substr(0, 5));
    p.run_for(0.3);
    p.menu(kDash - kW + 11);  // round to the dashboard
    EXPECT_EQ(p.line(0).substr(0, 7), "w2.505V") << p.line(0);
}

// Held longer, the step grows tenfold from the 8th repeat on (docs/firmware.md, the operator panel).
TEST(FirmwarePanel, HeldButtonAcceleratesTenfold) {
    Panel p;
    p.run_for(0.2);
    p.menu(kW);
    p.press(2, 2.0);  // the press at ~0.016 s, 15 repeats from ~0.51 s, every 0.104 s, the last at ~1.97 s
    // the press and repeats 1..7: 0.001 each; repeats 8..15: 0.010 each
    EXPECT_EQ(p.line(1), "0.088           ");
    EXPECT_EQ(p.ask("get w"), "ok w=0.088");
}

// A held button while the loop runs: the control is what it is without it (the panel is cooperative:
// sampling and the output instants are the timer's, and the steps' data lines are the same).
TEST(FirmwarePanel, HeldButtonKeepsControlAsWithoutIt) {
    std::vector<DataLine> runs[2];
    for (int held = 0; held < 2; ++held) {
        Panel p;
        EXPECT_EQ(p.ask("log on"), "ok log every=1");
        EXPECT_EQ(p.ask("set w 3"), "ok w=3.000");
        if (held) p.board.set_button(1, true);  // MINUS on the dashboard in automatic: it does nothing
        p.run_for(3.0);
        p.board.set_button(1, false);
        runs[held] = data_lines(p);
        const std::string st = p.ask("status");  // drop=rx,tx,log,events,samples: no sample missed
        const auto at = st.find("drop=");
        ASSERT_NE(at, std::string::npos) << st;
        EXPECT_EQ(st.substr(st.find(' ', at) - 2, 2), ",0") << st;
    }
    ASSERT_GT(runs[0].size(), 20u);
    // the same samples (matched by n), within 1 LSB
    size_t matched = 0;
    for (const auto& a : runs[0])
        for (const auto& b : runs[1])
            if (a.n == b.n) {
                ++matched;
                EXPECT_LE(std::labs(a.y - b.y), 5) << "n " << a.n;
                EXPECT_LE(std::labs(a.m - b.m), 5) << "n " << a.n;
            }
    EXPECT_GT(matched, runs[0].size() - 3);
}
