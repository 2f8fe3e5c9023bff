// The simavr harness against physics and the datasheet, with the probe image
// (tests/sim/firmware/harness_probe.cpp) in the simulated ATmega88.
#include <gtest/gtest.h>

#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_io.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "psdesign/sampling_design.hpp"
#include "pssim/board.hpp"
#include "pssim/fuses.hpp"
#include "pssim/ihex.hpp"
#include "pssim/runner.hpp"
#include "pssim/scenario.hpp"
#include "scenario_error.hpp"
#include "pssim/vcd.hpp"
#include "stk500_client.hpp"

using namespace pssim;

namespace {

struct Probe {
    Board board;
    std::vector<std::string> lines;
    explicit Probe(const std::string& eeprom = "", bool strict = false)
        : board(BoardOptions{PROBE_ELF, "", eeprom, strict}) {
        board.uart().on_line([this](double, const std::string& l) { lines.push_back(l); });
        board.start();
        wait_line(0.2);  // the boot banner
    }
    // Runs until a new line arrives (or `timeout` simulated seconds pass); returns it ("" on timeout).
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
    // y at every PWM edge over [t0, t1): the extremes of the ripple
    std::pair<double, double> ripple_extremes(double t0, double t1) {
        auto ys = std::make_shared<std::vector<double>>();
        board.pwm().on_edge([this, ys, t0](uint64_t c, bool) {
            const double t = board.sim().cycles_to_seconds(c);
            if (t >= t0) ys->push_back(board.plant().output(t));
        });
        board.sim().run_until(t1);
        double lo = 1e9, hi = -1e9;
        for (double y : *ys) lo = std::min(lo, y), hi = std::max(hi, y);
        return {lo, hi};
    }
};

std::string temp_path(const char* tag) {
    return std::string("/tmp/pssim-test-") + tag + "-" + std::to_string(::getpid());
}

}  // namespace

TEST(Harness, ConstantDutyGivesSteadyStateAndExactRipple) {
    Probe p;
    ASSERT_EQ(p.ask("pwm 2 511"), "ok");  // prescaler 8, duty 512/1024, T_OP = 1.024 ms
    const auto [lo, hi] = p.ripple_extremes(9.0, 9.2);  // 18 T after the start: the transient is gone
    const double mean = 0.5 * (lo + hi);
    EXPECT_NEAR(mean, 1.0 * 0.5 * 5.0, 2.5 * 0.02);  // K * D * 5 V
    const double exact = psdesign::ripple_exact(5.0, 0.5, 0.5, 1024.0 * 8 / 8e6);
    EXPECT_NEAR(hi - lo, exact, exact * 0.02);
    EXPECT_NEAR(p.board.pwm().mean_voltage(p.board.sim().cycles()), 2.5, 0.01);
}

TEST(Harness, ChamrazFigure9RippleIs245mV) {
    Probe p;
    // Timer1 fast PWM 10-bit, prescaler 1024, OCR1A = 255 at 8 MHz: 131 ms period, 32.8 ms on
    ASSERT_EQ(p.ask("pwm 5 255"), "ok");
    const auto [lo, hi] = p.ripple_extremes(9.0, 10.0);
    const double exact = psdesign::ripple_exact(5.0, 0.25, 0.5, 1024.0 * 1024.0 / 8e6);
    EXPECT_NEAR(hi - lo, exact, exact * 0.02);
    EXPECT_NEAR(hi - lo, 0.245, 0.245 * 0.02);  // the paper measured 240 mV
}

TEST(Harness, LoadSwitchChangesGainAndTimeConstant) {
    Probe p;
    ASSERT_EQ(p.ask("pwm 2 511"), "ok");
    p.board.sim().run_until(4.0);
    const double y0 = p.board.plant().output(4.0);
    p.board.set_load(true, 20e3);
    p.board.sim().run_until(4.0 + 1.0 / 3.0);
    const double y_inf = 2.5 * 2.0 / 3.0;  // K = 2/3
    const double expected = y_inf + (y0 - y_inf) * std::exp(-1.0);  // one T = 1/3 s later
    EXPECT_NEAR(p.board.plant().output(p.board.sim().time()), expected, 0.01 * y0);
    p.board.sim().run_until(7.0);
    EXPECT_NEAR(p.board.plant().output(7.0), y_inf, 0.02 * y_inf);
}

TEST(Harness, AdcCodeIsFloorOfVoltageTimes1024Over5) {
    Probe p;
    for (double v : {0.0, 0.003, 1.234, 2.5, 3.3333, 4.995, 5.2}) {
        p.board.adc().set_constant(4, v);
        const int expected = std::min(1023, int(std::floor(v * 1024 / 5.0)));
        EXPECT_EQ(p.ask("adc 4"), "adc=" + std::to_string(expected)) << v << " V";
    }
}

TEST(Harness, AdcSamplesThePlantAtTheHoldInstant) {
    Probe p;
    double t_start = -1;  // the first rising edge of OC1A
    p.board.pwm().on_edge([&](uint64_t c, bool level) {
        if (level && t_start < 0) t_start = p.board.sim().cycles_to_seconds(c);
    });
    ASSERT_EQ(p.ask("pwm 2 511"), "ok");
    for (double t : {0.1, 0.3, 0.6, 1.5}) {
        p.board.sim().run_until(t);  // on the rise: up to 5 V/s
        const std::string r = p.ask("adc 5");
        ASSERT_EQ(r.rfind("adc=", 0), 0u) << r;
        const int code = std::stoi(r.substr(4));
        EXPECT_EQ(code, p.board.adc().last_code(5));
        // the RC driven by the mean voltage 2.5 V since the first edge, at the sample-and-hold instant
        // (1.5 ADC clocks of 16 us after ADSC). +-1 LSB: the 1.3 mV ripple and the first PWM period,
        // which still runs with the old OCR1A, are not in this model.
        const double ts = p.board.adc().last_sample_time(5);
        EXPECT_GT(ts, t);
        const double y = 2.5 * (1 - std::exp(-(ts - t_start) / 0.5));
        EXPECT_NEAR(code, std::floor(y * 1024 / 5.0), 1.0) << "at " << ts;
    }
}

TEST(Harness, UartRoundTripAndLinePacing) {
    Probe p;
    std::vector<uint64_t> injected;
    std::pair<Probe*, std::vector<uint64_t>*> context(&p, &injected);  // outlives the simulator's use
    avr_irq_register_notify(avr_io_getirq(p.board.sim().avr(), AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT),
                            [](avr_irq_t*, uint32_t, void* param) {
                                auto* self = static_cast<std::pair<Probe*, std::vector<uint64_t>*>*>(param);
                                self->second->push_back(self->first->board.sim().cycles());
                            },
                            &context);
    EXPECT_EQ(p.ask("echo hello simavr"), "ok HELLO SIMAVR");
    ASSERT_EQ(injected.size(), std::string("echo hello simavr\n").size());
    const uint64_t frame = 10 * 8 * (25 + 1);  // 10 bits at U2X, UBRR = 25 (38462 baud): 2080 cycles
    for (size_t i = 1; i < injected.size(); ++i) EXPECT_GE(injected[i] - injected[i - 1], frame);
    EXPECT_EQ(p.ask("set nosuch 1"), "err unknown parameter");
    // the pacing follows the rate the firmware configured: UBRR0 = 51 with U2X is 19200 baud
    p.board.sim().avr()->data[0xC4] = 51;
    injected.clear();
    p.board.uart().send_line("echo slower", p.board.sim().time());
    p.wait_line(0.5);
    ASSERT_GE(injected.size(), 5u);
    for (size_t i = 1; i < injected.size(); ++i) EXPECT_GE(injected[i] - injected[i - 1], uint64_t(10 * 8 * 52));
}

TEST(Harness, EepromSurvivesPowerCyclesThroughTheFile) {
    const std::string file = temp_path("eeprom");
    std::remove(file.c_str());
    int first = 0;
    {
        Probe p(file);
        ASSERT_EQ(p.lines.size(), 1u);
        std::sscanf(p.lines[0].c_str(), "boot mcusr=%*x boots=%d", &first);
        EXPECT_EQ(p.ask("ee 300 42"), "ok");
        p.board.power_cycle();  // saves the file, powers on again
        EXPECT_EQ(p.wait_line(0.2), "boot mcusr=01 boots=" + std::to_string((first + 1) & 255));
        p.board.save_eeprom();
    }
    {
        Probe p(file);  // a new process would see the same
        EXPECT_EQ(p.lines[0], "boot mcusr=01 boots=" + std::to_string((first + 2) & 255));
        EXPECT_EQ(p.ask("eer 300"), "ee=42");
    }
    std::remove(file.c_str());
}

TEST(Harness, ResetKindIsVisibleInMcusr) {
    Probe p;
    EXPECT_EQ(p.lines[0].substr(0, 16), "boot mcusr=01 bo");  // power-on: PORF
    p.board.sim().external_reset();
    EXPECT_EQ(p.wait_line(0.2).substr(0, 13), "boot mcusr=02");  // EXTRF
    p.board.uart().send_line("hang", p.board.sim().time());
    EXPECT_EQ(p.wait_line(0.2).substr(0, 13), "boot mcusr=08");  // WDRF after ~16 ms
}

TEST(Harness, EepromWritesTakeTheirHardwareTime) {
    Probe p;
    ASSERT_EQ(p.ask("eeblock 100 8 170", 1.0), "ok");
    const auto& w = p.board.eeprom().writes();
    ASSERT_GE(w.size(), 8u);
    for (size_t i = w.size() - 7; i < w.size(); ++i)
        EXPECT_GE(w[i].cycle - w[i - 1].cycle, uint64_t(3.4e-3 * 8e6)) << i;  // eeprom_busy_wait saw EEPE
}

TEST(Harness, PowerCutDuringAnEepromWriteTearsThatByteOnly) {
    const std::string file = temp_path("cut");
    std::remove(file.c_str());
    Probe p(file);
    const size_t before = p.board.eeprom().writes().size();
    p.board.uart().send_line("eeblock 100 10 170", p.board.sim().time());
    // run until the 5th byte of the block has started, then cut 1 ms into its write window
    while (p.board.eeprom().writes().size() < before + 5) ASSERT_TRUE(p.board.sim().run_for(0.0005));
    const uint64_t fifth = p.board.eeprom().writes().back().cycle;
    p.board.eeprom().cut_power_at(fifth + 8000, 7);
    p.board.sim().run_for(0.1);
    ASSERT_TRUE(p.board.eeprom().was_cut());
    EXPECT_NEAR(double(p.board.sim().cycles()), double(fifth + 8000), 2.0);
    EXPECT_EQ(p.board.eeprom().torn_address(), 104);
    const auto ee = p.board.eeprom().contents();
    for (int a = 100; a < 104; ++a) EXPECT_EQ(ee[a], 170) << a;
    EXPECT_NE(ee[104], 170);
    EXPECT_NE(ee[104], 0xFF);
    for (int a = 105; a < 110; ++a) EXPECT_EQ(ee[a], 0xFF) << a;
    // restart from the EEPROM left behind
    p.board.power_cycle();
    p.wait_line(0.2);
    EXPECT_EQ(p.ask("eer 104"), "ee=" + std::to_string(ee[104]));
    EXPECT_EQ(p.ask("eer 103"), "ee=170");
    std::remove(file.c_str());
}

TEST(Harness, PowerCutBetweenWritesLeavesWholeBytes) {
    Probe p;
    const size_t before = p.board.eeprom().writes().size();
    p.board.uart().send_line("eeblock 200 2 7", p.board.sim().time());
    while (p.board.eeprom().writes().size() < before + 2) ASSERT_TRUE(p.board.sim().run_for(0.0005));
    const uint64_t second = p.board.eeprom().writes().back().cycle;
    p.board.eeprom().cut_power_at(second + 27200 + 2000, 3);  // after the last write window
    p.board.sim().run_for(0.1);
    ASSERT_TRUE(p.board.eeprom().was_cut());
    EXPECT_EQ(p.board.eeprom().torn_address(), -1);
    const auto ee = p.board.eeprom().contents();
    EXPECT_EQ(ee[200], 7);
    EXPECT_EQ(ee[201], 7);
    EXPECT_EQ(ee[202], 0xFF);
}

TEST(Harness, StackHighWaterFollowsRecursionDepth) {
    Probe p;
    ASSERT_EQ(p.ask("deep 5"), "ok");
    const int free5 = p.board.sim().stack_report().free_bytes();
    ASSERT_EQ(p.ask("deep 25"), "ok");
    const int free25 = p.board.sim().stack_report().free_bytes();
    EXPECT_GE(free5 - free25, 20 * 16);  // >= 16 bytes per level
    EXPECT_FALSE(p.board.sim().stack_report().overflowed);
}

TEST(Harness, StackOverflowIsDetected) {
    Probe p;
    p.board.uart().send_line("deep 200", p.board.sim().time());  // ~4 KB of stack in 1 KB of SRAM
    p.board.sim().run_for(0.1);
    EXPECT_TRUE(p.board.sim().stack_report().overflowed);
    bool warned = false;
    for (const auto& w : p.board.sim().warnings()) warned = warned || w.find("stack overflow") != std::string::npos;
    EXPECT_TRUE(warned);
}

TEST(Harness, StrictModeStopsOnATimer1ModeSimavrGetsWrong) {
    Probe p("", true);
    const Scenario sc = parse_scenario_text("0.05 uart pwm14\n1.0 end\n", "test");
    const RunResult r = run_scenario(p.board, sc, 1.0);
    EXPECT_NE(r.strict_failure.find("mode 14"), std::string::npos) << r.strict_failure;
    EXPECT_LT(r.end_s, 0.5);
}

TEST(Harness, StrictModeAcceptsTheRecommendedPwmPattern) {
    Probe p("", true);
    const Scenario sc = parse_scenario_text("0.05 uart pwm 2 300\n0.5 uart pwm 2 700\n1.0 end\n", "test");
    const RunResult r = run_scenario(p.board, sc, 1.0);
    EXPECT_EQ(r.strict_failure, "");
    EXPECT_NEAR(r.end_s, 1.0, 1e-3);
}

TEST(Harness, VcdFileHasTheSignals) {
    const std::string file = temp_path("vcd");
    {
        Probe p;
        ASSERT_EQ(p.ask("pwm 2 511"), "ok");
        p.board.sim().run_until(0.2);
        p.board.write_vcd(file);
    }
    std::ifstream f(file);
    std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_NE(all.find("$var wire 1"), std::string::npos);
    EXPECT_NE(all.find("oc1a_pb1"), std::string::npos);
    EXPECT_NE(all.find("y_V"), std::string::npos);
    EXPECT_GT(std::count(all.begin(), all.end(), '#'), 300);  // time stamps of PWM edges and samples
    // time stamps never go backwards
    long last = -1;
    std::istringstream in(all);
    for (std::string l; std::getline(in, l);)
        if (!l.empty() && l[0] == '#') {
            const long t = std::stol(l.substr(1));
            EXPECT_GT(t, last);
            last = t;
        }
    std::remove(file.c_str());
}

TEST(Scenario, MalformedLinesNameTheFileAndLine) {
    EXPECT_EQ(scenario_error("0.1 uart hi\nabc uart x\n").substr(0, 7), "s.txt:2");
    EXPECT_NE(scenario_error("1 load sideways\n").find("s.txt:1"), std::string::npos);
    EXPECT_NE(scenario_error("1 adc 9 1.0\n").find("0..7"), std::string::npos);
    EXPECT_NE(scenario_error("1 fly away\n").find("unknown command 'fly'"), std::string::npos);
    EXPECT_NE(scenario_error("1\n").find("needs a command"), std::string::npos);
    EXPECT_NE(scenario_error("-1 end\n").find("negative"), std::string::npos);
    EXPECT_EQ(scenario_error("# comment\n\n0.5 load on\n0.6 load off\n1 end\n"), "no error");
    EXPECT_THROW(preset_scenario("fig99"), InputError);
}

// Found by tests/fuzz/fuzz_scenario: numbers beyond an int as a channel or button (int() of them was
// undefined behaviour), and a press whose release time overflows to infinity.
TEST(Scenario, HugeNumbersAreRefusedNotConverted) {
    EXPECT_EQ(scenario_error("1 adc 1e300 2.5\n"), "s.txt:1: ADC channel must be 0..7");
    EXPECT_EQ(scenario_error("1 adc -1e300 2.5\n"), "s.txt:1: ADC channel must be 0..7");
    EXPECT_EQ(scenario_error("1 button 3e96 press\n"), "s.txt:1: button must be 0..3");
    EXPECT_EQ(scenario_error("1 button 0.5 press\n"), "s.txt:1: button must be 0..3");
    EXPECT_EQ(scenario_error("1e308 press S1 1e308\n"), "s.txt:1: the release time is not a number");
    EXPECT_EQ(scenario_error("1 adc 4 2.5\n1 button 3 press\n1e300 press S1 1e300\n"), "no error");
}

TEST(Scenario, PresetsFollowThePaper) {
    const Scenario f12 = preset_scenario("fig12");
    int steps = 0;
    for (const auto& e : f12.events) steps += e.kind == Event::Kind::uart && e.text.rfind("set w", 0) == 0;
    EXPECT_EQ(steps, 2);
    EXPECT_GE(f12.end_time(), 9.0);
    const Scenario f13 = preset_scenario("fig13");
    bool on = false, off = false;
    for (const auto& e : f13.events) {
        if (e.kind == Event::Kind::load_on) on = e.t == 3.0 && e.value == 20000;
        if (e.kind == Event::Kind::load_off) off = e.t == 6.0;
    }
    EXPECT_TRUE(on && off);
}

namespace {
// An Intel HEX file with `bytes` at `address` (one data record per 16 bytes, then EOF).
void write_hex(const std::string& path, uint16_t address, const std::vector<uint8_t>& bytes) {
    std::ofstream f(path);
    for (size_t i = 0; i < bytes.size(); i += 16) {
        const size_t n = std::min<size_t>(16, bytes.size() - i);
        const uint16_t a = uint16_t(address + i);
        unsigned sum = unsigned(n) + (a >> 8) + (a & 0xFF);
        char buf[16];
        std::snprintf(buf, sizeof buf, ":%02X%04X00", unsigned(n), a);
        f << buf;
        for (size_t k = 0; k < n; ++k) {
            std::snprintf(buf, sizeof buf, "%02X", bytes[i + k]);
            f << buf;
            sum += bytes[i + k];
        }
        std::snprintf(buf, sizeof buf, "%02X\n", (0x100 - (sum & 0xFF)) & 0xFF);
        f << buf;
    }
    f << ":00000001FF\n";
}
}  // namespace

TEST(Harness, StartsAtTheBootloaderAndLoadsHexImages) {
    // A stand-in "bootloader" at 0x1C00 (BOOTSZ = 512 words) that jumps to the application: jmp 0.
    const std::string boot = temp_path("boot.hex"), app = std::string(PROBE_ELF).substr(0, std::string(PROBE_ELF).size() - 3) + "hex";
    write_hex(boot, 0x1C00, {0x0C, 0x94, 0x00, 0x00});
    Board b(BoardOptions{app, boot, "", false, "atmega88"});  // a HEX names no device
    EXPECT_EQ(b.sim().boot_address(), 0x1C00u);
    std::vector<std::string> lines;
    b.uart().on_line([&](double, const std::string& l) { lines.push_back(l); });
    b.start();
    EXPECT_EQ(b.sim().avr()->pc, 0x1C00u);
    b.sim().run_for(0.05);
    ASSERT_FALSE(lines.empty());
    EXPECT_EQ(lines[0].substr(0, 13), "boot mcusr=01");  // the application from the .hex, via the jump
    b.uart().send_line("hang", b.sim().time());  // a watchdog reset starts at the boot address again
    b.sim().run_for(0.05);
    ASSERT_GE(lines.size(), 2u);
    EXPECT_EQ(lines.back().substr(0, 13), "boot mcusr=08");
    std::remove(boot.c_str());
}

TEST(Harness, TakesTheDeviceFromTheElf) {
    EXPECT_EQ(image_mcu(PROBE_ELF), "atmega88");
    const std::string hex = std::string(PROBE_ELF).substr(0, std::string(PROBE_ELF).size() - 3) + "hex";
    EXPECT_EQ(image_mcu(hex), "");
    EXPECT_EQ(resolve_mcu("", hex, ""), kProductMcu);
    EXPECT_EQ(resolve_mcu("", hex, PROBE_ELF), "atmega88");
    EXPECT_EQ(resolve_mcu("atmega328p", PROBE_ELF, ""), "atmega328p");
}

TEST(Harness, RefusesImagesThatCannotBeRight) {
    const std::string boot = temp_path("boot0.hex");
    write_hex(boot, 0x0000, {0x0C, 0x94, 0x00, 0x00});
    EXPECT_THROW(Board(BoardOptions{PROBE_ELF, boot, "", false}), InputError);  // a bootloader at 0
    EXPECT_THROW(Board(BoardOptions{"", "", "", false}), InputError);           // nothing to run
    std::remove(boot.c_str());
}

namespace {
// psboot alone on a board: the STK500 universal command that reads a fuse (avrdude's ISP bytes a, b).
struct FuseBoard {
    Board board;
    stk::Client client{board};
    explicit FuseBoard(BoardOptions o) : board(std::move(o)) {
        board.start();
        board.sim().run_for(0.01);
    }
    int read(uint8_t a, uint8_t b) {
        std::vector<uint8_t> v;
        if (!client.in_sync_ok({0x56, a, b, 0x00, 0x00, stk::kEop}, 1, &v)) return -1;
        return v[0];
    }
    std::vector<int> fuses() { return {read(0x50, 0x00), read(0x58, 0x08), read(0x50, 0x08), read(0x58, 0x00)}; }
};
}  // namespace

// Issue 12 item 10: simavr reads flash[Z] for an LPM after SPMCSR = BLBSET | SPMEN; psboot's fuse
// reads answered flash bytes 0..3. Low, high, extended, lock as docs/bootloader.md burns them.
TEST(Harness, FuseReadsThroughPsbootAnswerTheChipsFuses) {
    FuseBoard m168(BoardOptions{"", BOOT_M168_HEX, "", false, "atmega168"});
    EXPECT_EQ(m168.board.sim().avr()->flash[0], 0xFF);  // erased: the old answer would be 0xFF
    EXPECT_EQ(m168.fuses(), (std::vector<int>{0xE2, 0xDD, 0xFC, 0xEF}));
    BoardOptions o{"", BOOT_M88_HEX, "", false, "atmega88"};
    o.fuses = Fuses{0x62, 0xDF, 0xF9, 0x3F};
    FuseBoard m88(o);
    EXPECT_EQ(m88.fuses(), (std::vector<int>{0x62, 0xDF, 0xF9, 0x3F}));
    // the substitution is for the LPM right after BLBSET only: flash reads of 0..3 stay flash
    const std::string app = std::string(PROBE_ELF).substr(0, std::string(PROBE_ELF).size() - 3) + "hex";
    FuseBoard with_app(BoardOptions{app, BOOT_M88_HEX, "", false, "atmega88"});
    with_app.board.sim().external_reset();  // psboot listens for 1 s after an external reset
    with_app.board.sim().run_for(0.01);
    EXPECT_EQ(with_app.fuses(), (std::vector<int>{0xE2, 0xDD, 0xFC, 0xEF}));
    std::vector<uint8_t> first;
    ASSERT_TRUE(with_app.client.read('F', 0, 4, first));
    const uint8_t* flash = with_app.board.sim().avr()->flash;
    EXPECT_EQ(first, std::vector<uint8_t>(flash, flash + 4));
    EXPECT_NE(first, (std::vector<uint8_t>{0xE2, 0xEF, 0xFC, 0xDD}));
}

TEST(Harness, FuseStringsAndDefaults) {
    EXPECT_EQ(parse_fuses("E2,DD,FC,EF"), (Fuses{0xE2, 0xDD, 0xFC, 0xEF}));
    EXPECT_EQ(parse_fuses("0x62,0xdf,f9,3F"), (Fuses{0x62, 0xDF, 0xF9, 0x3F}));
    for (const char* bad : {"", "E2", "E2,DD,FC", "E2,DD,FC,", "E2,DD,FC,EF,00", "E2,DD,FC,100", "G2,DD,FC,EF", "0x,DD,FC,EF"})
        EXPECT_THROW(parse_fuses(bad), InputError) << bad;
    EXPECT_EQ(documented_fuses("atmega168"), (Fuses{0xE2, 0xDD, 0xFC, 0xEF}));
    EXPECT_EQ(documented_fuses("atmega88"), documented_fuses("atmega168"));
    EXPECT_EQ(fuse_byte_for_z(documented_fuses("atmega88"), 1), 0xEF);  // Z = 1: the lock bits
    EXPECT_EQ(fuse_byte_for_z(documented_fuses("atmega88"), 4), -1);
}

namespace {
std::string hex_error(const std::string& text) {
    const std::string f = temp_path("ihex");
    std::ofstream(f) << text;
    std::string what = "no error";
    try {
        read_intel_hex(f, 8192);
    } catch (const InputError& e) {
        what = e.what();
        what = what.substr(what.find(':') + 1);  // without the file name
    }
    std::remove(f.c_str());
    return what;
}
}  // namespace

// Issue 12 item 12: simavr's reader loads a file with a bad checksum (and stops at the record); the
// harness's reader checks every record before anything is loaded.
TEST(Harness, IntelHexRecordsAreValidated) {
    const std::string eof = ":00000001FF\n";
    EXPECT_EQ(hex_error(":0400000001020304F2\n" + eof), "no error");
    EXPECT_EQ(hex_error(":0400000001020304F3\n" + eof), "1: checksum error (the record's bytes sum to 0x1, not 0)");
    EXPECT_EQ(hex_error(":0400000001020304F2\r\n:00000001FF\r\n"), "no error");  // CR LF
    EXPECT_EQ(hex_error(":0400000001020304F2\n:02000006000AEE\n" + eof), "2: unknown record type 0x6");
    EXPECT_EQ(hex_error(":04000000010203F2\n" + eof), "1: byte count 4 does not match the record's 3 data bytes");
    EXPECT_EQ(hex_error("04000000010203F2\n" + eof), "1: not an Intel HEX record (no ':')");
    EXPECT_EQ(hex_error(":0400000001020304F2\n"), " no end-of-file record (a truncated file?)");
    EXPECT_EQ(hex_error(":0400000001020304F2\n" + eof + ":0400000001020304F2\n"), "3: data after the end-of-file record");
    EXPECT_EQ(hex_error(":0420000001020x04F2\n" + eof), "1: '0x' is not a hex byte");
    EXPECT_EQ(hex_error(eof), " no flash data");
    // 8 KB flash: the last byte is 0x1FFF; type 04 moves the address to 0x10000
    EXPECT_EQ(hex_error(":021FFE000102DE\n" + eof), "no error");
    EXPECT_EQ(hex_error(":041FFE0001020304D5\n" + eof), "1: data at 0x1FFE..0x2001 beyond the 8 KB flash");
    EXPECT_EQ(hex_error(":020000040001F9\n:0400000001020304F2\n" + eof), "2: data at 0x10000..0x10003 beyond the 8 KB flash");
    // avr-objcopy's EEPROM space (0x810000) is not flash: skipped; start-address records are accepted
    EXPECT_EQ(hex_error(":02000004008179\n:0400000001020304F2\n:020000040000FA\n:0400000001020304F2\n:0400000300001C00DD\n" + eof),
              "no error");
    const std::string f = temp_path("ihex-ok");
    std::ofstream(f) << ":0400000001020304F2\n:0400040005060708DE\n:02001000AABB89\n" << eof;
    const auto chunks = read_intel_hex(f, 8192);
    std::remove(f.c_str());
    ASSERT_EQ(chunks.size(), 2u);  // contiguous records are merged
    EXPECT_EQ(chunks[0].address, 0u);
    EXPECT_EQ(chunks[0].data, (std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7, 8}));
    EXPECT_EQ(chunks[1].address, 0x10u);
}

// Issue 12 item 13: a refused `set w` must not produce a step; item 15: run_scenario's duration runs
// past the scenario's `end`.
TEST(Harness, ScenarioRefusalsAreMatchedToTheirLines) {
    Probe p;
    const Scenario sc = parse_scenario_text(
        "0.02 uart pwm 2 614\n0.02 uart set nosuch 1\n0.05 uart set w 3\n0.3 uart frobnicate\n0.5 end\n", "t.txt");
    const RunResult r = run_scenario(p.board, sc, 1.5);
    EXPECT_NEAR(r.end_s, 1.5, 1e-6);
    ASSERT_EQ(r.refused.size(), 2u);
    EXPECT_EQ(r.refused[0].where, "t.txt:2");
    EXPECT_EQ(r.refused[0].command, "set nosuch 1");
    EXPECT_EQ(r.refused[0].reply, "err unknown parameter");
    EXPECT_EQ(r.refused[1].where, "t.txt:4");
    EXPECT_EQ(r.refused[1].reply, "err unknown command");
    ASSERT_EQ(r.steps.size(), 1u);  // the probe answers `set w 3` with ok
    EXPECT_DOUBLE_EQ(r.steps[0].to_V, 3.0);
    EXPECT_NE(metrics_table(r).find("t.txt:4: 'frobnicate' -> err unknown command"), std::string::npos) << metrics_table(r);
}

// A --eeprom file that is not 512 bytes is the user's, not ours: refused before the run, untouched.
TEST(Harness, EepromFileOfTheWrongSizeIsRefused) {
    const std::string f = temp_path("ee-short");
    std::ofstream(f, std::ios::binary) << std::string(300, 'x');
    Board b(BoardOptions{PROBE_ELF, "", f, false});
    EXPECT_THROW(b.start(), InputError);
    std::ifstream in(f, std::ios::binary);
    EXPECT_EQ(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), std::string(300, 'x'));
    std::remove(f.c_str());
}

// The fuse read window, instruction by instruction (a hand-assembled image): an LPM right after
// SPMCSR = BLBSET | SPMEN reads a fuse byte, one four NOPs later reads flash again; OUT and STS, LPM
// into r0 and LPM Rd, Z+ (Z still incremented).
TEST(Harness, FuseReadWindowIsTheDatasheetsThreeCycles) {
    const std::vector<uint16_t> words{
        0xE009,          // ldi r16, BLBSET | SPMEN
        0xE0E0, 0xE0F0,  // Z = 0
        0xBF07,          // out SPMCSR, r16
        0x9144,          // lpm r20, Z         -> low fuse
        0xBF07,          // out SPMCSR, r16
        0x0000, 0x0000, 0x0000, 0x0000,  // four cycles: BLBSET has expired
        0x9154,          // lpm r21, Z         -> flash[0] (0x09, the ldi's low byte)
        0xE0E1,          // Z = 1
        0xBF07,          // out SPMCSR, r16
        0x95C8,          // lpm                -> r0 = lock bits
        0xE0E3,          // Z = 3
        0x9300, 0x0057,  // sts SPMCSR, r16    (avr-libc's boot_lock_fuse_bits_get)
        0x0000,          // nop
        0x9165,          // lpm r22, Z+        -> high fuse, Z = 4
        0x94F8, 0x9588,  // cli; sleep: simavr stops
    };
    std::vector<uint8_t> bytes;
    for (uint16_t w : words) bytes.push_back(uint8_t(w)), bytes.push_back(uint8_t(w >> 8));
    const std::string hex = temp_path("fuse-window.hex");
    write_hex(hex, 0, bytes);
    Simulator sim(8000000, "atmega88");
    sim.load_application(hex);
    sim.power_on();
    EXPECT_FALSE(sim.run_for(0.001));  // ends in cli; sleep
    EXPECT_EQ(sim.data(20), 0xE2);
    EXPECT_EQ(sim.data(21), 0x09);
    EXPECT_EQ(sim.data(0), 0xEF);
    EXPECT_EQ(sim.data(22), 0xDD);
    EXPECT_EQ(sim.data(30), 4);
    std::remove(hex.c_str());
}
