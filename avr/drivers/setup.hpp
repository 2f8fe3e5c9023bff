// Every register the drivers configure at start, in one flash table walked by one loop: 2 bytes per
// register instead of an LDI/STS pair (6 B) in each driver's init function. The order is the order of
// the writes (it matters for simavr 1.6, see the comments). Interrupts must be off: the tick and the
// PWM interrupts are enabled here and run from the first sei().
#pragma once
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <stdint.h>

#include "../board/board_map.hpp"
#include "adc.hpp"
#include "uart.hpp"

namespace setup_detail {
struct RegWrite {
    uint8_t addr;  // data-space address (all of these are below 0x100)
    uint8_t value;
};
#define PSC_REG(r) uint8_t(_SFR_MEM_ADDR(r))

static_assert(board::kCpuHz / 8 / board::kUartBaud - 1 == 25, "UBRR = 25 for 38400 baud with U2X");
static_assert(board::kCpuHz / 64 / 125 == 1000, "Timer0: 1 kHz at 8 MHz with /64 and OCR0A = 124");
static_assert(board::kPwmTop == 1023 && board::kPwmPrescaler == 8, "Timer1: mode 7 with /8");
}  // namespace setup_detail

inline void drivers_setup() {
    using setup_detail::RegWrite;
    static const RegWrite kSetup[] PROGMEM = {
        // UART (uart.hpp): U2X before UBRR0L, since simavr 1.6 takes the baud timing at the UBRR0L
        // write (the order is harmless on hardware); TXEN is never cleared again. The frame format 8N1
        // (UCSR0C = 0x06) and UBRR0H = 0 are the reset values, which the bootloader leaves as they are
        // (psboot.S): not written (4 B)
        {PSC_REG(UCSR0A), 1 << U2X0},
        {PSC_REG(UBRR0L), 25},
        {PSC_REG(UCSR0B), kUartUcsr0b},
        // PWM (pwm.hpp): PB1 output, low (PORTB is 0 from reset) while OC1A is disconnected; mode 7, /8
        {PSC_REG(DDRB), 1 << board::kPwmPortBBit},
        {PSC_REG(TCCR1A), (1 << WGM11) | (1 << WGM10)},
        {PSC_REG(TCCR1B), (1 << WGM12) | (1 << CS11)},
        {PSC_REG(TIMSK1), 1 << TOIE1},
        // ADC (adc.hpp): no digital input buffers on the two inputs, AVCC, /64, interrupt
        {PSC_REG(DIDR0), (1 << board::kPlantAdcChannel) | (1 << board::kSetpointAdcChannel)},
        {PSC_REG(ADMUX), adc_detail::kAdmux | board::kPlantAdcChannel},
        {PSC_REG(ADCSRA), adc_detail::kAdcsra},
        // 1 ms tick (tick.hpp): Timer0 CTC, /64, OCR0A after the clock (simavr 1.6 complains about an
        // OCR write while the timer is off); only the compare interrupt (simavr raises TOV in CTC too)
        {PSC_REG(TCCR0A), 1 << WGM01},
        {PSC_REG(TCCR0B), (1 << CS01) | (1 << CS00)},
        {PSC_REG(OCR0A), 124},
        {PSC_REG(TIMSK0), 1 << OCIE0A},
        // idle sleep, enabled once: the main loop is the only code that sleeps
        {PSC_REG(SMCR), 1 << SE},
    };
    // LPM Z+ and ST X in asm: 16 B against the compiler's 28 B. The table is < 256 B, so the low byte
    // of Z meets the end's only at the end.
    const RegWrite* z = kSetup;
    asm volatile(
        "ldi r27, 0\n"
        "1: lpm r26, Z+\n\t"
        "lpm __tmp_reg__, Z+\n\t"
        "st X, __tmp_reg__\n\t"
        "cpi r30, lo8(%[end])\n\t"
        "brne 1b"
        : "+z"(z)
        : [end] "i"(kSetup + sizeof kSetup / sizeof kSetup[0])
        : "r26", "r27", "memory");
}
#undef PSC_REG
