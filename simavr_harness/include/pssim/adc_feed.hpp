// Answers every ADC conversion with the voltage of its channel's source at the instant the
// sample-and-hold closes: the conversion trigger (ADC_IRQ_OUT_TRIGGER, raised when the firmware sets
// ADSC) plus 1.5 ADC clocks (13.5 for the first conversion after ADEN). The input is set at the trigger
// and held until the next one, because simavr 1.6 computes the result only when ADCL/ADCH are read.
// simavr scales by 1023 instead of 1024; the millivolts fed are chosen so that the code the firmware
// reads equals the hardware's floor(V * 1024 / 5 V), clamped to 0..1023.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "pssim/simulator.hpp"

struct avr_irq_t;

namespace pssim {

class AdcFeed {
public:
    using Source = std::function<double(double t_s)>;  // volts at the sampling instant

    explicit AdcFeed(Simulator& sim);
    void set_source(uint8_t channel, Source s);
    void set_constant(uint8_t channel, double volts);
    // Called for every conversion: channel, S/H instant (s), code.
    void on_sample(std::function<void(uint8_t, double, uint16_t)> fn) { listeners_.push_back(std::move(fn)); }

    // The hardware code for a voltage, and the millivolts that make simavr 1.6 produce it.
    static uint16_t hardware_code(double volts);
    static uint32_t simavr_millivolts(uint16_t code);

    uint16_t last_code(uint8_t channel) const { return last_code_[channel & 7]; }
    double last_sample_time(uint8_t channel) const { return last_time_[channel & 7]; }  // s, the S/H instant
    uint64_t conversions() const { return conversions_; }

private:
    static void on_trigger(::avr_irq_t* irq, uint32_t value, void* param);
    static void on_adcsra(::avr_irq_t* irq, uint32_t value, void* param);

    Simulator& sim_;
    std::array<Source, 8> sources_{};
    std::vector<std::function<void(uint8_t, double, uint16_t)>> listeners_;
    std::array<uint16_t, 8> last_code_{};
    std::array<double, 8> last_time_{};
    bool first_ = true;
    bool enabled_ = false;
    uint64_t conversions_ = 0;
};

}  // namespace pssim
