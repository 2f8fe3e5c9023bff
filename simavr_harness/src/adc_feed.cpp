#include "pssim/adc_feed.hpp"

#include <simavr/avr_adc.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_io.h>

#include <cmath>
#include <cstring>

namespace pssim {

namespace {
constexpr uint16_t kAdcsra = 0x7A;
constexpr uint8_t kAden = 0x80;
}  // namespace

AdcFeed::AdcFeed(Simulator& sim) : sim_(sim) {
    avr_t* avr = sim.avr();
    avr_irq_register_notify(avr_io_getirq(avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER), on_trigger, this);
    avr_irq_register_notify(avr_iomem_getirq(avr, kAdcsra, nullptr, AVR_IOMEM_IRQ_ALL), on_adcsra, this);
}

void AdcFeed::set_source(uint8_t channel, Source s) { sources_.at(channel) = std::move(s); }

void AdcFeed::set_constant(uint8_t channel, double volts) {
    set_source(channel, [volts](double) { return volts; });
}

uint16_t AdcFeed::hardware_code(double volts) {
    const double c = std::floor(volts * 1024.0 / 5.0);
    return uint16_t(c < 0 ? 0 : (c > 1023 ? 1023 : c));
}

uint32_t AdcFeed::simavr_millivolts(uint16_t code) {
    // simavr: code = mV * 1023 / 5000 (integer). The smallest mV giving `code`: ceil(code * 5000 / 1023).
    return (uint32_t(code) * 5000u + 1022u) / 1023u;
}

void AdcFeed::on_adcsra(avr_irq_t*, uint32_t, void* param) {
    auto* self = static_cast<AdcFeed*>(param);
    const bool en = self->sim_.avr()->data[kAdcsra] & kAden;
    if (en && !self->enabled_) self->first_ = true;  // the first conversion after ADEN takes 25 clocks
    self->enabled_ = en;
}

void AdcFeed::on_trigger(avr_irq_t*, uint32_t value, void* param) {
    auto* self = static_cast<AdcFeed*>(param);
    avr_adc_mux_t mux;
    static_assert(sizeof mux == sizeof(uint32_t) || sizeof mux == sizeof(unsigned long), "mux layout");
    unsigned long raw = value;
    std::memcpy(&mux, &raw, sizeof mux < sizeof raw ? sizeof mux : sizeof raw);
    if (mux.kind != ADC_MUX_SINGLE || mux.src > 7) return;
    const uint8_t ch = uint8_t(mux.src);
    avr_t* avr = self->sim_.avr();
    const uint8_t adps = avr->data[kAdcsra] & 0x7;
    const uint32_t prescaler = adps ? (1u << adps) : 2u;
    const double hold_clocks = self->first_ ? 13.5 : 1.5;
    self->first_ = false;
    const double t = self->sim_.time() + hold_clocks * prescaler / self->sim_.frequency();
    const double volts = self->sources_[ch] ? self->sources_[ch](t) : 0.0;
    const uint16_t code = hardware_code(volts);
    self->last_code_[ch] = code;
    self->last_time_[ch] = t;
    ++self->conversions_;
    for (auto& fn : self->listeners_) fn(ch, t, code);
    avr_raise_irq(avr_io_getirq(avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0 + ch), simavr_millivolts(code));
}

}  // namespace pssim
