// Firmware timing in simavr (a benchmark: numbers, not assertions): the sampling jitter, the cycles of
// each interrupt and of the main loop's work per sample, and the CPU load at T_v = 0.11 s and 1 ms.
// Usage: bench_firmware [image.elf [mcu]]
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <simavr/sim_avr.h>

#include "pssim/board.hpp"
#include "pssim/runner.hpp"

namespace {

struct Range {
    const char* name;
    uint32_t lo, hi;
    uint64_t cycles = 0, calls = 0, worst = 0, current = 0;
};

void run(const std::string& image, const std::string& mcu, const char* tv) {
    pssim::Board b(pssim::BoardOptions{image, "", "", false, mcu});
    std::vector<Range> ranges;
    for (const auto& v : {std::pair<const char*, const char*>{"__vector_14", "tick ISR (TIMER0_COMPA)"},
                          {"__vector_21", "ADC ISR"},
                          {"__vector_13", "PWM ISR (TIMER1_OVF)"},
                          {"__vector_18", "UART RX ISR"},
                          {"__vector_19", "UART UDRE ISR"}}) {
        uint32_t a = 0, n = 0;
        if (b.sim().code_symbol(v.first, a, n) && n) ranges.push_back({v.second, a, a + n});
    }
    // An ISR call starts when the PC reaches its first instruction and ends at a reti (the last
    // instruction executed); cycles in between are the ISR's, including what it calls.
    Range* active = nullptr;
    const uint8_t* flash = b.sim().avr()->flash;
    b.sim().set_instruction_hook([&ranges, &active, flash](uint32_t pc, uint64_t cy) {
        if (!active) {
            for (auto& r : ranges)
                if (pc == r.lo) {
                    active = &r;
                    r.current = 0;
                    ++r.calls;
                }
        }
        if (!active) return;
        active->current += cy;
        active->cycles += cy;
        if (flash[pc] == 0x18 && flash[pc + 1] == 0x95) {  // reti
            active->worst = std::max(active->worst, active->current);
            active = nullptr;
        }
    });
    std::vector<double> samples;
    b.adc().on_sample([&samples](uint8_t ch, double t, uint16_t) {
        if (ch == 5) samples.push_back(t);
    });
    b.start();
    b.uart().send_line(std::string("set tv ") + tv, 0.02);
    b.uart().send_line("set w 3", 0.05);
    const double dur = 3.0;
    b.run_until(dur);
    // jitter: sampling intervals against T_v, after the set lines took effect
    const double tv_s = std::atof(tv);
    double lo = 1e9, hi = -1e9;
    for (size_t i = 1; i < samples.size(); ++i) {
        if (samples[i - 1] < 0.3) continue;
        const double d = samples[i] - samples[i - 1] - tv_s;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
    }
    std::printf("T_v = %s s: %zu samples, interval - T_v in [%+.3f, %+.3f] us (%.0f..%.0f cycles)\n", tv,
                samples.size(), lo * 1e6, hi * 1e6, lo * 8e6, hi * 8e6);
    uint64_t isr_total = 0;
    for (const auto& r : ranges) {
        std::printf("  %-24s %8llu calls, worst %4llu cycles, mean %6.1f\n", r.name, (unsigned long long)r.calls,
                    (unsigned long long)r.worst, r.calls ? double(r.cycles) / r.calls : 0.0);
        isr_total += r.cycles;
    }
    std::printf("  interrupts take %.2f %% of the CPU\n", 100.0 * isr_total / (dur * 8e6));
}

}  // namespace

int main(int argc, char** argv) {
    const std::string image = argc > 1 ? argv[1] : FW_IMAGE;
    const std::string mcu = argc > 2 ? argv[2] : FW_MCU;
    std::printf("Firmware timing in simavr (%s on %s)\n", image.c_str(), mcu.c_str());
    run(image, mcu, "0.11");
    run(image, mcu, "0.005");  // the shortest T_v the firmware takes (docs/protocol.md)
    return 0;
}
