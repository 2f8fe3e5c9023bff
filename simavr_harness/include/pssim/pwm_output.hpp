// The OC1A (PB1) pin as the RC sees it, with the exact cycle of every edge. Taken from Timer1's
// compare-output IRQ (the PORTB pin IRQ of simavr 1.6 is wrong), repeats dropped; when COM1A is
// disconnected the pin follows PORTB1; with DDRB1 = 0 the pin is not driven (0 V into the RC).
// Also checks the firmware's Timer1 use against simavr 1.6's known defects (warn, or fail with strict).
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "pssim/simulator.hpp"

namespace pssim {

class PwmOutput {
public:
    using EdgeFn = std::function<void(uint64_t cycle, bool level)>;

    PwmOutput(Simulator& sim, bool strict);
    void on_edge(EdgeFn fn) { listeners_.push_back(std::move(fn)); }

    bool level() const { return level_; }
    // Mean pin voltage over the last complete PWM period (rising edge to rising edge); the level if
    // the pin has not toggled for a whole period of the timer.
    double mean_voltage(uint64_t now) const;
    uint64_t edges() const { return edges_; }
    uint8_t timer_mode() const { return wgm_; }

    // For strict runs: the first defect found, empty if none.
    const std::string& strict_failure() const { return strict_failure_; }

private:
    void update_pin(uint64_t cycle);
    void check_mode();
    void defect(const std::string& what);
    void report_high_only();

    Simulator& sim_;
    bool strict_;
    bool compare_level_ = false, level_ = false;
    uint8_t tccr1a_ = 0, tccr1b_ = 0, wgm_ = 0, portb_ = 0, ddrb_ = 0;
    uint64_t last_rise_ = 0, prev_rise_ = 0, last_fall_ = 0, high_in_last_period_ = 0, edges_ = 0;
    uint64_t last_tov_ = 0;
    uint16_t ocr1a_ = 0;
    uint64_t high_only_at_ = 0;  // a write that changed only OCR1A's high byte, unless the next one comes at once
    std::vector<EdgeFn> listeners_;
    std::string strict_failure_;

    friend struct PwmHooks;
};

}  // namespace pssim
