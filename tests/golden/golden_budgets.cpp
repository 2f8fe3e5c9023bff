// The worst-case cycles of each interrupt of the application over the fig12 and fig13 runs, for the
// budget table (tests/golden/budgets.txt, checked by budgets.sh). An ISR call starts when the PC reaches
// the vector's first instruction and ends at its reti; cycles in between are the ISR's, including what
// it calls (the method of tests/firmware/bench_firmware.cpp).
// Usage: golden_budgets IMAGE.elf   prints "isr NAME CYCLES" lines
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <simavr/sim_avr.h>

#include "pssim/board.hpp"
#include "pssim/runner.hpp"
#include "pssim/scenario.hpp"

namespace {

struct Range {
    const char* name;
    uint32_t lo, hi;
    uint64_t worst = 0, current = 0, calls = 0;
};

const std::pair<const char*, const char*> kVectors[] = {{"__vector_14", "tick_TIMER0_COMPA"},
                                                        {"__vector_21", "adc_ADC"},
                                                        {"__vector_13", "pwm_TIMER1_OVF"},
                                                        {"__vector_18", "uart_rx_USART_RX"},
                                                        {"__vector_19", "uart_udre_USART_UDRE"}};

void measure(const std::string& image, const char* preset, std::vector<Range>& worst) {
    pssim::Board b(pssim::BoardOptions{image, "", "", false, ""});
    std::vector<Range> ranges;
    for (const auto& v : kVectors) {
        uint32_t a = 0, n = 0;
        if (b.sim().code_symbol(v.first, a, n) && n) ranges.push_back({v.second, a, a + n});
    }
    Range* active = nullptr;
    const uint8_t* flash = b.sim().avr()->flash;
    b.sim().set_instruction_hook([&ranges, &active, flash](uint32_t pc, uint64_t cy) {
        if (!active)
            for (auto& r : ranges)
                if (pc == r.lo) active = &r, r.current = 0, ++r.calls;
        if (!active) return;
        active->current += cy;
        if (flash[pc] == 0x18 && flash[pc + 1] == 0x95) {  // reti
            active->worst = std::max(active->worst, active->current);
            active = nullptr;
        }
    });
    b.start();
    pssim::run_scenario(b, pssim::preset_scenario(preset), 0);
    for (const auto& r : ranges) {
        auto it = std::find_if(worst.begin(), worst.end(), [&r](const Range& w) { return std::string(w.name) == r.name; });
        if (it == worst.end()) worst.push_back(r);
        else it->worst = std::max(it->worst, r.worst), it->calls += r.calls;
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) return std::fprintf(stderr, "usage: golden_budgets IMAGE.elf\n"), 2;
    std::vector<Range> worst;
    try {
        for (const char* p : {"fig12", "fig13"}) measure(argv[1], p, worst);
    } catch (const std::exception& e) {
        return std::fprintf(stderr, "golden_budgets: %s\n", e.what()), 2;
    }
    for (const auto& r : worst)
        if (r.calls) std::printf("isr %s %llu\n", r.name, (unsigned long long)r.worst);
    return 0;
}
