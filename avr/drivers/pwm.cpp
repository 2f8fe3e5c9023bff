#include "pwm.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

#include "../board/board_map.hpp"

static_assert(board::kPwmTop == 1023 && board::kPwmPrescaler == 8, "pwm.cpp implements mode 7 with /8");

namespace pwm_detail {
volatile uint16_t g_target;
}
using pwm_detail::g_target;

namespace {
bool g_connected;  // interrupt context only
}  // namespace

void pwm_init() {
    PORTB &= uint8_t(~(1 << board::kPwmPortBBit));
    DDRB |= 1 << board::kPwmPortBBit;
    TCCR1A = (1 << WGM11) | (1 << WGM10);  // mode 7, OC1A disconnected: PB1 low
    TCCR1B = (1 << WGM12) | (1 << CS11);   // /8
    TIMSK1 = 1 << TOIE1;
}

ISR(TIMER1_OVF_vect) {
    const uint16_t t = g_target;
    if (t == 0) {
        if (g_connected) {
            TCCR1A = (1 << WGM11) | (1 << WGM10);
            g_connected = false;
        }
        return;
    }
    const uint16_t ocr = uint16_t(t - 1);
    OCR1A = ocr ^ 1;
    OCR1A = ocr;
    if (!g_connected) {  // TCCR1A is written only on a change: simavr reconfigures the timer on it
        TCCR1A = (1 << COM1A1) | (1 << WGM11) | (1 << WGM10);
        g_connected = true;
    }
}
