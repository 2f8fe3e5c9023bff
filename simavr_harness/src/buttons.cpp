#include "pssim/buttons.hpp"

#include <simavr/avr_ioport.h>
#include <simavr/sim_avr.h>

#include <stdexcept>
#include <string>

#include "../../avr/board/board_map.hpp"
#include "pssim/simulator.hpp"

namespace pssim {

Buttons::Buttons(Simulator& sim) : sim_(sim) {
    sim.on_reset([this] { after_reset(); });
}

uint8_t Buttons::bit(int n) {
    if (n < 0 || n >= board::kButtonCount) throw std::out_of_range("button " + std::to_string(n) + ": S1..S4 are 0..3");
    return board::kButtonPortCBit[n];
}

void Buttons::set(int n, bool pressed) {
    const uint8_t m = uint8_t(1u << bit(n));
    mask_ = pressed ? uint8_t(mask_ | m) : uint8_t(mask_ & ~m);
    avr_t* avr = sim_.avr();
    avr_ioport_external_t ext{};
    ext.name = 'C';
    ext.mask = mask_;
    ext.value = 0;  // pressed lines read low
    avr_ioctl(avr, AVR_IOCTL_IOPORT_SET_EXTERNAL('C'), &ext);
    avr_ioport_state_t st{};
    avr_ioctl(avr, AVR_IOCTL_IOPORT_GETSTATE('C'), &st);
    if (st.ddr & m) return;  // an output: the AVR's level stays on the line
    avr_irq_t* irq = avr_io_getirq(avr, AVR_IOCTL_IOPORT_GETIRQ('C'), bit(n));
    if (pressed) avr_raise_irq(irq, 0);
    else if (st.port & m) avr_raise_irq(irq, 1);  // the pull-up; without it the open line keeps its level
}

// After avr_reset every PORTC pin is an input without pull-up and PINC reads 0: the IRQs say so too.
void Buttons::after_reset() {
    for (int n = 0; n < board::kButtonCount; ++n)
        avr_raise_irq(avr_io_getirq(sim_.avr(), AVR_IOCTL_IOPORT_GETIRQ('C'), bit(n)), 0);
}

}  // namespace pssim
