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

// The operator panel's image (FW_PANEL_MCU's: the ATmega88 product's itself since round 6, so its
// lines repeat the product's) against the product's: the sampling jitter with a button held (S2 on the dashboard in automatic: read, debounced,
// repeated, no change) and without; the wait from the end of the ADC interrupt to the control step's
// start (control_service() entered next: the main-loop work in between); and the cycles of each
// panel_service() call (one pass's panel work: an LCD byte, the buttons, at most one field printed),
// from its first instruction to the return.
void run_panel(const std::string& image, const std::string& mcu, bool held, const char* tv) {
    pssim::Board b(pssim::BoardOptions{image, "", "", false, mcu});
    uint32_t lo = 0, n = 0, adc_lo = 0, adc_n = 0, ctl = 0, ctl_n = 0;
    const bool panel = b.sim().code_symbol("_Z13panel_servicev", lo, n) && n;
    if (!b.sim().code_symbol("__vector_21", adc_lo, adc_n) || !b.sim().code_symbol("_Z15control_servicev", ctl, ctl_n)) {
        std::printf("no ADC vector or control_service in %s\n", image.c_str());
        return;
    }
    avr_t* avr = b.sim().avr();
    const uint8_t* flash = avr->flash;
    uint32_t ret_pc = 0;  // while in a call: the byte address it returns to
    uint64_t current = 0, worst = 0, total = 0, calls = 0;
    uint64_t now = 0, adc_done = 0, wait_worst = 0, wait_total = 0, waits = 0;
    b.sim().set_instruction_hook([&](uint32_t pc, uint64_t cy) {
        now += cy;
        if (pc >= adc_lo && pc < adc_lo + adc_n && flash[pc] == 0x18 && flash[pc + 1] == 0x95) adc_done = now;  // reti
        if (adc_done && pc == ctl) {
            if (now > 2400000) {  // after the set lines (0.3 s): their law design is no sample's
                wait_worst = std::max(wait_worst, now - adc_done);
                wait_total += now - adc_done;
                ++waits;
            }
            adc_done = 0;
        }
        if (!panel) return;
        if (!ret_pc && pc == lo) {
            // the hook runs after the instruction: a PUSH has put one byte above the return address, and
            // an interrupt taken right after it (the PC is then outside the function) two more
            const uint16_t op = uint16_t(flash[pc] | flash[pc + 1] << 8);
            const uint16_t sp = uint16_t(avr->data[0x5D] | avr->data[0x5E] << 8);
            const bool interrupted = avr->pc < lo || avr->pc >= lo + n;
            const uint16_t at = uint16_t(sp + 1 + ((op & 0xFE0F) == 0x920F ? 1 : 0) + (interrupted ? 2 : 0));
            ret_pc = uint32_t((avr->data[at] << 8 | avr->data[at + 1]) * 2);
            current = 0;
            ++calls;
        }
        if (!ret_pc) return;
        if (pc == ret_pc) {
            worst = std::max(worst, current);
            total += current;
            ret_pc = 0;
            return;
        }
        current += cy;
    });
    std::vector<double> samples;
    b.adc().on_sample([&samples](uint8_t ch, double t, uint16_t) {
        if (ch == 5) samples.push_back(t);
    });
    b.start();
    b.uart().send_line(std::string("set tv ") + tv, 0.02);
    b.uart().send_line("set w 3", 0.05);
    if (held) b.set_button(1, true);
    const double dur = 3.0;
    b.run_until(dur);
    double lo_d = 1e9, hi_d = -1e9;
    for (size_t i = 1; i < samples.size(); ++i) {
        if (samples[i - 1] < 0.3) continue;
        const double d = samples[i] - samples[i - 1] - std::atof(tv);
        lo_d = std::min(lo_d, d);
        hi_d = std::max(hi_d, d);
    }
    std::printf("%s, T_v = %s s, %s: %zu samples, interval - T_v in [%+.3f, %+.3f] us\n", panel ? "panel image" : "product",
                tv, held ? "S2 held" : "no button", samples.size(), lo_d * 1e6, hi_d * 1e6);
    std::printf("  ADC result -> control step: worst %llu cycles, mean %.1f (%llu samples)\n",
                (unsigned long long)wait_worst, waits ? double(wait_total) / waits : 0.0, (unsigned long long)waits);
    if (panel)
        std::printf("  panel_service: %llu calls, worst %llu cycles (%.1f us), mean %.1f\n", (unsigned long long)calls,
                    (unsigned long long)worst, worst / 8.0, calls ? double(total) / calls : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
    const std::string image = argc > 1 ? argv[1] : FW_IMAGE;
    const std::string mcu = argc > 2 ? argv[2] : FW_MCU;
    std::printf("Firmware timing in simavr (%s on %s)\n", image.c_str(), mcu.c_str());
    run(image, mcu, "0.11");
    run(image, mcu, "0.005");  // the shortest T_v the firmware takes (docs/protocol.md)
    if (argc <= 1) {
        const std::string panel = std::string(FW_DIR) + "/pscontrol-" FW_PANEL_MCU ".elf";
        run(panel, FW_PANEL_MCU, "0.11");
        for (const char* tv : {"0.11", "0.005"}) {
            run_panel(image, mcu, false, tv);
            run_panel(panel, FW_PANEL_MCU, false, tv);
            run_panel(panel, FW_PANEL_MCU, true, tv);
        }
    }
    return 0;
}
