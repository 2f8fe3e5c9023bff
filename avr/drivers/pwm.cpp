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
uint16_t g_ocr;    // the OCR1A last written (interrupt context only)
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
    // simavr 1.6 applies an OCR1A write at once (hardware buffers it until TOP), so a value below the
    // ISR's own latency (35..60 cycles = 4..8 counts at /8) misses that period's compare: rewritten every
    // period, an output of 4 counts held the pin high for ~85 ms after a watchdog reset
    // (FirmwareStore.HungMainLoop...: y = 1.989 V instead of 2.000 V at 6 s). Such a value is written
    // once; larger ones every period, as before (writing only on a change broke Fig. 13's recovery in
    // simavr).
    if (ocr >= 8 || ocr != g_ocr || !g_connected) {
        OCR1A = ocr ^ 1;
        OCR1A = ocr;
        g_ocr = ocr;
    }
    if (!g_connected) {  // TCCR1A is written only on a change: simavr reconfigures the timer on it
        TCCR1A = (1 << COM1A1) | (1 << WGM11) | (1 << WGM10);
        g_connected = true;
    }
}
