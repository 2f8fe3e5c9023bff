// The sampling schedule, run from the 1 ms tick so that sampling instants are set by the timer, not by
// the main loop: every T_v the tick starts a conversion of the plant's ADC channel (then, if the
// setpoint comes from the potentiometer, of ADC4); the ADC interrupt hands the result to the main loop.
// The output computed from a sample is applied eps * T_v after that sample, again by the tick (at once
// if that instant has passed, e.g. eps = 0). The PWM itself takes a new value at its next period
// (<= 1.024 ms later).
#pragma once
#include <stdint.h>

struct Reading {
    uint16_t y;    // ADC code of the plant
    uint16_t pot;  // ADC code of the potentiometer (if read)
};

// Takes effect at once: a shorter T_v ends the sampling period in progress.
void sampler_configure(uint16_t tv_ms, uint16_t delay_ms, bool read_pot);
bool sampler_take(Reading& r);          // true once per new sample (main loop, interrupts on)
void sampler_apply(uint16_t counts);    // the output for the last sample taken, 0..1024 (main loop)
// samples the main loop did not take before the next one: sampler_detail::g_s.overruns, which `status`
// reads by address with interrupts off (shell.cpp's kDropCounters)

// The state the main loop and the interrupts share: the tick and ADC interrupts are in assembly
// (drivers/tick.cpp, drivers/adc.cpp) and reach the fields by these offsets.
namespace sampler_detail {
struct Sampler {
    // written by the main loop (interrupts off), read by the interrupts
    uint16_t tv_ms, delay_ms;
    uint16_t pending;  // the latest output computed, applied when phase reaches delay_ms
    // written by the interrupts
    uint16_t phase;  // ms since the last sampling instant (tick only)
    uint16_t y, pot, overruns;
};
extern volatile Sampler g_s;
}  // namespace sampler_detail
