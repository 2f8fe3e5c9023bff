#include "tick.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "../board/board_map.hpp"

static_assert(board::kCpuHz / 64 / 125 == 1000, "Timer0: 1 kHz at 8 MHz with /64 and OCR0A = 124");

void tick_init() {
    TCCR0A = 1 << WGM01;                 // CTC, TOP = OCR0A
    TCCR0B = (1 << CS01) | (1 << CS00);  // /64
    OCR0A = 124;  // after the clock: simavr 1.6 complains about an OCR write while the timer is off
    TIMSK0 = 1 << OCIE0A;
}

ISR(TIMER0_COMPA_vect) { on_tick(); }
