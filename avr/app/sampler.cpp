#include "sampler.hpp"

#include <avr/interrupt.h>

#include "../drivers/flags.hpp"
#include "../drivers/pwm.hpp"

// The interrupts' side is in assembly, in the drivers (tick.cpp: the sampling and output instants,
// adc.cpp: the results); sampler.hpp holds the state both sides share.
namespace sampler_detail {
volatile Sampler g_s;
}
using sampler_detail::g_s;

namespace {
// Behind a pointer the compiler cannot see through: LDD/STD (2 B) instead of LDS/STS (4 B).
volatile sampler_detail::Sampler& state() {
    volatile sampler_detail::Sampler* s = &g_s;
    asm("" : "+r"(s));
    return *s;
}
}  // namespace

// Called before interrupts are first enabled, and from the main loop with them on.
void sampler_configure(uint16_t tv_ms, uint16_t delay_ms, bool read_pot) {
    volatile sampler_detail::Sampler& s = state();
    const uint8_t sreg = SREG;
    cli();
    s.tv_ms = tv_ms;
    s.delay_ms = delay_ms;
    // cleared, then set if asked (CBI, SBRC, SBI: flags::put's branches take two words more), with the
    // interrupts still off, so that the tick never sees the flag cleared in between
    flags::clear(flags::kReadPot);
    if (read_pot) flags::set(flags::kReadPot);
    SREG = sreg;
}

// The main loop's calls run with interrupts on (no SREG to save).
bool sampler_take(Reading& r) {
    if (!flags::test(flags::kSampleReady)) return false;
    volatile sampler_detail::Sampler& s = state();
    cli();
    r.y = s.y;
    r.pot = s.pot;
    flags::clear(flags::kSampleReady);
    sei();
    return true;
}

void sampler_apply(uint16_t counts) {
    volatile sampler_detail::Sampler& s = state();
    cli();
    s.pending = counts;
    // the instant is past (or eps = 0): now; otherwise the tick applies it
    if (s.phase >= s.delay_ms) pwm_set_from_isr(counts);
    sei();
}
