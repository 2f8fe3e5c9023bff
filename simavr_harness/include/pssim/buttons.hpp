// The MiniMEXLE's buttons S1..S4 on PC0..PC3 (avr/board/board_map.hpp), the lines the LCD's D4..D7
// share. A pressed button pulls its line low through a series resistor: the AVR reads it low while the
// pin is an input (pull-up on or not); while the AVR drives the pin as an output the line carries what
// the AVR drives, so the LCD is not disturbed. Released: the pull-up (PORTC bit set) reads high.
//
// simavr 1.6's ports: a level raised on a pin IRQ is overwritten by the next PORTC/DDRC write (an
// input with PORT = 1 gets 1, an output its PORT bit), so a press is set as the port's "external" value
// (AVR_IOCTL_IOPORT_SET_EXTERNAL: used for inputs only) and raised at once when the pin is an input.
// avr_reset clears PINC but not the pin IRQs' filtered values; they are brought back in line after
// every reset, else a released button reads low after a power cycle.
#pragma once
#include <cstdint>

namespace pssim {

class Simulator;

class Buttons {
public:
    explicit Buttons(Simulator& sim);
    void set(int n, bool pressed);  // n 0..3 = S1..S4; throws std::out_of_range otherwise
    bool pressed(int n) const { return (mask_ >> bit(n)) & 1; }

private:
    static uint8_t bit(int n);
    void after_reset();

    Simulator& sim_;
    uint8_t mask_ = 0;  // PORTC bits held low
};

}  // namespace pssim
