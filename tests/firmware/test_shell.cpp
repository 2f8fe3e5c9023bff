// The UART shell: every command, every kind of bad input, a flood of random bytes during control, and the
// faults a hostile test found (issue 13, item 9): bursts that overflow the receive buffer, data lines
// slower than T_v, load during a save, commands at T_v = 1 ms.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <sstream>

#include "firmware_board.hpp"

using namespace fwtest;

namespace {
// The fifth number of status's drop=: samples the main loop missed.
long missed_samples(const std::string& status) {
    const auto at = status.find("drop=");
    if (at == std::string::npos) return -1;
    std::istringstream s(status.substr(at + 5));
    long v[5];
    char comma;
    s >> v[0] >> comma >> v[1] >> comma >> v[2] >> comma >> v[3] >> comma >> v[4];
    return s ? v[4] : -1;
}
}  // namespace

TEST(FirmwareShell, EveryCommandAnswers) {
    FirmwareBoard f;
    EXPECT_EQ(f.ask("version"), "ok pscontrol 0.3.0 p3 " FW_MCU);
    EXPECT_EQ(f.ask("status").substr(0, 17), "ok mode=auto w=0 ");
    EXPECT_EQ(f.ask("get"), "ok algo=ps mode=auto kr=1.000 ti=0.500 td=0.000 tv=0.110 eps=1.000 w=0.000 "
                            "m=0.000 wsrc=uart");
    EXPECT_EQ(f.ask("get kr"), "ok kr=1.000");
    EXPECT_EQ(f.ask("set kr 1.5"), "ok kr=1.500");
    EXPECT_EQ(f.ask("set ti 0.037"), "ok ti=0.037");
    EXPECT_EQ(f.ask("set ti 1000"), "ok ti=1000.000");
    EXPECT_EQ(f.ask("set algo bilinear-pi"), "ok algo=bilinear-pi");
    EXPECT_EQ(f.ask("mode manual"), "ok mode=manual");
    EXPECT_EQ(f.ask("mode auto"), "ok mode=auto");
    EXPECT_EQ(f.ask("save", 1.0), "ok saved slot=0 seq=1");
    EXPECT_EQ(f.ask("defaults"), "ok defaults");
    EXPECT_EQ(f.ask("get kr"), "ok kr=1.000");
    EXPECT_EQ(f.ask("load"), "ok loaded slot=0 seq=1");
    EXPECT_EQ(f.ask("get kr"), "ok kr=1.500");
    EXPECT_EQ(f.ask("log every 5"), "ok log every=5");
    EXPECT_EQ(f.ask("log on"), "ok log every=1");
    EXPECT_EQ(f.ask("log off"), "ok log every=0");
    const size_t from = f.lines.size();
    const auto ev = f.event_lines();
    ASSERT_FALSE(ev.empty());
    EXPECT_EQ(f.replies.back().substr(0, 10), "ok events=");
    EXPECT_EQ(f.replies.back(), "ok events=" + std::to_string(ev.size()));
    // protocol 3: the count is the last line, after the lines it counts
    ASSERT_GT(f.lines.size(), from);
    size_t last = f.lines.size() - 1;
    while (last > from && f.lines[last].rfind("ok events=", 0) != 0) --last;
    for (size_t i = last + 1; i < f.lines.size(); ++i) EXPECT_NE(f.lines[i].rfind("ev ", 0), 0u) << f.lines[i];
    EXPECT_EQ(f.ask("boot"), "err 14");  // no bootloader in this board
}

TEST(FirmwareShell, BadInputGetsErrAndChangesNothing) {
    FirmwareBoard f;
    const std::string before = f.ask("get");
    static const std::string overlong(70, 'x');
    // the numbers of docs/protocol.md ("Errors")
    const std::pair<const char*, const char*> cases[] = {
        {"set kr abc", "err 1"},               // bad number
        {"set kr 1.2345", "err 1"},
        {"set kr -1", "err 1"},
        {"set kr 31", "err 2"},                // out of range
        {"set tv 0", "err 2"},
        {"set w 5.5", "err 2"},
        {"set ti 0.001", "err 22"},            // 16 + gain too high for fixed point (K_I = 110)
        {"set nosuch 1", "err 5"},             // unknown parameter
        {"set kr", "err 6"},                   // missing argument
        {"set", "err 6"},
        {"mode", "err 6"},
        {"log", "err 6"},
        {"set kr 1 2", "err 7"},               // too many arguments
        {"get kr ti", "err 7"},
        {"log every 1 2", "err 7"},
        {"get nosuch", "err 5"},
        {"mode fast", "err 3"},                // unknown choice
        {"set algo pid", "err 3"},
        {"log sideways", "err 3"},
        {"log every", "err 3"},
        {"log on 2", "err 3"},
        {"log every 10001", "err 2"},
        {"log every 99999999", "err 2"},
        {"log every x", "err 1"},
        {"frobnicate", "err 4"},               // unknown command
        {"help", "err 4"},
        {"status now", "err 7"},
        {overlong.c_str(), "err 8"},           // line too long
        {"set kr \x01" "1", "err 9"},          // bad character
        {"set kr 1\x80", "err 9"},
    };
    for (const auto& c : cases) EXPECT_EQ(f.ask(c.first), c.second) << c.first;
    f.board.uart().send(std::string("set kr 2\0\n", 10), f.board.sim().time());  // a NUL is a bad character
    EXPECT_EQ(f.wait_reply(0.5), "err 9");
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
    EXPECT_NE(st.find("mode=auto"), std::string::npos) << st;    expect_ram_budget(f.board, "the flood");
}

// A burst of commands whose replies are longer than they are overflows the 32-byte receive buffer. A line
// that lost bytes must be refused whole (err 10, once), never run: no value nobody sent, and no fragment
// left to spoil the next line.
TEST(FirmwareShell, BurstThatOverflowsTheReceiveBufferRunsNoDamagedLine) {
    FirmwareBoard f;
    std::set<std::string> sent{"0.000"};
    std::string burst;
    int lines = 0;
    for (int i = 1; i <= 40; ++i) {
        char v[16];
        std::snprintf(v, sizeof v, "%d.%03d", i % 5, (i * 111) % 1000);
        sent.insert(v);
        burst += "status\nset w " + std::string(v) + "\n";
        lines += 2;
    }
    const size_t from = f.replies.size();
    f.board.uart().send(burst, f.board.sim().time());  // back to back at 38400 baud
    f.run_until(f.board.sim().time() + 2.0);
    int lost = 0, answered = 0;
    for (size_t i = from; i < f.replies.size(); ++i) {
        const std::string& r = f.replies[i];
        ++answered;
        if (r == "err 10") ++lost;
        else if (r.rfind("ok w=", 0) == 0) EXPECT_TRUE(sent.count(r.substr(5))) << "a value nobody sent: " << r;
        else EXPECT_EQ(r.substr(0, 8), "ok mode=") << r;  // nothing else: no joined line ran or failed
    }
    EXPECT_GT(lost, 0) << "the burst did not overflow the buffer: the test tests nothing";
    EXPECT_LE(answered, lines);  // at most one reply a line
    // the burst's last line may have lost its end: an empty line ends it (err 10 or nothing), and then
    // nothing is left to spoil the next line
    const std::string end = f.ask("", 0.2);
    EXPECT_TRUE(end == "err 10" || end == "(no reply)") << end;
    EXPECT_EQ(f.ask("status").substr(0, 8), "ok mode=");
    const std::string w = f.ask("get w");
    EXPECT_TRUE(sent.count(w.substr(5))) << w;
}

// Data lines that take longer to send (~12 ms) than T_v = 10 ms: commands still get through at once.
TEST(FirmwareShell, CommandsGetThroughWhileDataLinesOutrunTheLine) {
    FirmwareBoard f;
    EXPECT_EQ(f.ask("set tv 0.01"), "ok tv=0.010");
    EXPECT_EQ(f.ask("log on"), "ok log every=1");
    f.run_until(f.board.sim().time() + 1.0);
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(f.ask("status", 0.2).substr(0, 8), "ok mode=") << i;
        EXPECT_EQ(f.ask("get tv", 0.2), "ok tv=0.010") << i;
        f.run_until(f.board.sim().time() + 0.2);
    }
    EXPECT_EQ(f.ask("log off", 0.2), "ok log every=0");
    EXPECT_EQ(f.ask("status", 0.2).substr(0, 8), "ok mode=");
    size_t data = 0;
    for (const auto& l : f.lines) data += l.rfind("n:", 0) == 0;
    EXPECT_GT(data, 50u);  // data lines were sent meanwhile (those in a reply's way are dropped, counted)
}

// ... and avrdude's sync still resets the board into psboot, which answers it.
TEST(FirmwareShell, AvrdudeSyncReachesTheBootloaderWhileDataLinesOutrunTheLine) {
    FirmwareBoard f("", FW_IMAGE, FW_BOOT_IMAGE);
    EXPECT_EQ(f.ask("set tv 0.01"), "ok tv=0.010");
    EXPECT_EQ(f.ask("log on"), "ok log every=1");
    f.run_until(f.board.sim().time() + 1.0);
    std::vector<uint8_t> after;
    bool collecting = false;
    f.board.uart().on_byte([&](uint64_t, uint8_t b) {
        if (collecting) after.push_back(b);
    });
    f.board.uart().send("0 ", f.board.sim().time());  // STK_GET_SYNC, CRC_EOP
    f.run_until(f.board.sim().time() + 0.3);           // the reset (60 ms watchdog) into psboot
    collecting = true;
    f.board.uart().send("0 ", f.board.sim().time());
    f.run_until(f.board.sim().time() + 0.2);
    bool in_sync = false;
    for (size_t i = 0; i + 1 < after.size(); ++i) in_sync = in_sync || (after[i] == 0x14 && after[i + 1] == 0x10);
    EXPECT_TRUE(in_sync) << after.size() << " bytes after the second sync, none STK_INSYNC STK_OK";
}

// A load while a save is being written is refused like a second save: it would load the older record,
// and the save's reply would come after the load's.
TEST(FirmwareShell, LoadDuringASaveIsBusy) {
    FirmwareBoard f;
    EXPECT_EQ(f.ask("set kr 2"), "ok kr=2.000");
    const size_t from = f.replies.size();
    f.board.uart().send("save\nload\nsave\n", f.board.sim().time());
    f.run_until(f.board.sim().time() + 1.0);
    ASSERT_EQ(f.replies.size(), from + 3);
    EXPECT_EQ(f.replies[from], "err 11");
    EXPECT_EQ(f.replies[from + 1], "err 11");
    EXPECT_EQ(f.replies[from + 2], "ok saved slot=0 seq=1");
    EXPECT_EQ(f.ask("load"), "ok loaded slot=0 seq=1");
    EXPECT_EQ(f.ask("get kr"), "ok kr=2.000");
}

// Commands must not cost the controller samples at the shortest T_v (docs/protocol.md: 5 ms; shorter is
// refused: at 1, 2 and 3 ms these commands back to back cost samples, the laws' redesigns at a `set`
// taking milliseconds). `status`, `get` and `events` are answered a piece per main-loop pass.
TEST(FirmwareShell, CommandsCostNoSamplesAtTheShortestTv) {
    FirmwareBoard f;
    EXPECT_EQ(f.ask("set ti 1"), "ok ti=1.000");
    EXPECT_EQ(f.ask("set tv 0.005"), "ok tv=0.005");
    EXPECT_EQ(f.ask("set w 2.5"), "ok w=2.500");
    f.run_until(f.board.sim().time() + 0.5);
    const long before = missed_samples(f.ask("status"));
    ASSERT_GE(before, 0);
    const char* algos[] = {"bilinear-pid", "euler-pid", "euler-pi", "bilinear-pi", "ps"};
    for (int i = 0; i < 10; ++i) {
        EXPECT_EQ(f.ask("get").substr(0, 8), "ok algo=");
        EXPECT_EQ(f.ask("status").substr(0, 8), "ok mode=");
        EXPECT_EQ(f.ask("get tv"), "ok tv=0.005");
        EXPECT_EQ(f.ask("set w 2.5"), "ok w=2.500");
        EXPECT_EQ(f.ask("set m 1"), "ok m=1.000");
        EXPECT_EQ(f.ask(std::string("set algo ") + algos[i % 5]), std::string("ok algo=") + algos[i % 5]);
        EXPECT_EQ(f.ask(i % 2 ? "set kr 1.2" : "set kr 0.9").substr(0, 6), "ok kr=");
        EXPECT_EQ(f.ask(i % 2 ? "set ti 0.9" : "set ti 1"), i % 2 ? "ok ti=0.900" : "ok ti=1.000");
        EXPECT_EQ(f.ask("log every 1000"), "ok log every=1000");
        EXPECT_EQ(f.ask("frobnicate"), "err 4");
        EXPECT_EQ(f.ask("events").substr(0, 10), "ok events=");
        f.run_until(f.board.sim().time() + 0.1);  // the listing
    }
    const long after = missed_samples(f.ask("status"));
    EXPECT_EQ(after, before) << "samples missed while answering commands at T_v = 5 ms";
    EXPECT_EQ(f.ask("set tv 0.004"), "err 2");
}

TEST(FirmwareShell, LogEvery0IsOff) {
    FirmwareBoard f;
    EXPECT_EQ(f.ask("log every 3"), "ok log every=3");
    EXPECT_EQ(f.ask("log every 0"), "ok log every=0");
    const size_t n = f.lines.size();
    f.run_until(f.board.sim().time() + 1.0);
    for (size_t i = n; i < f.lines.size(); ++i) EXPECT_NE(f.lines[i].rfind("n:", 0), 0u) << f.lines[i];
}

// "ev SEQ SAMPLE KIND ARG": every event carries its argument, also slot 0's save (kind 8).
TEST(FirmwareShell, EveryEventLineCarriesItsArgument) {
    FirmwareBoard f;
    EXPECT_EQ(f.ask("save", 1.0), "ok saved slot=0 seq=1");
    EXPECT_EQ(f.ask("save", 1.0), "ok saved slot=1 seq=2");
    EXPECT_EQ(f.ask("set kr 2"), "ok kr=2.000");
    int saved0 = 0, saved1 = 0, param_kr = 0;
    for (const auto& l : f.event_lines()) {
        std::istringstream s(l.substr(3));
        unsigned long seq, n, kind, arg;
        std::string rest;
        ASSERT_TRUE(s >> seq >> n >> kind >> arg) << l;
        EXPECT_FALSE(s >> rest) << l;
        saved0 += kind == 8 && arg == 0;
        saved1 += kind == 8 && arg == 1;
        param_kr += kind == 7 && arg == 2;  // ParamId::kr
    }
    EXPECT_EQ(saved0, 1);
    EXPECT_EQ(saved1, 1);
    EXPECT_EQ(param_kr, 1);
}
