// The sampling schedule, run from the 1 ms tick so that sampling instants are set by the timer, not by
// the main loop: every T_v the tick starts a conversion of the plant's ADC channel (then, if the
// setpoint comes from the potentiometer, of ADC4); the ADC interrupt hands the result to the main loop.
// The output computed from sample n is applied eps * T_v after that sample, again by the tick (eps = 0:
// at once). The PWM itself takes a new value at its next period (<= 1.024 ms later).
#pragma once
#include <stdint.h>

struct Reading {
    uint32_t n;         // sample index since boot (samples the main loop took; see sampler_overruns)
    uint16_t at_ms;     // tick of the sampling instant (wraps; only differences are used)
    uint16_t y;         // ADC code of the plant
    uint16_t pot;       // ADC code of the potentiometer (if read)
};

void sampler_configure(uint16_t tv_ms, bool read_pot);  // takes effect at the next sample
bool sampler_take(Reading& r);                          // true once per new sample
// Applies `counts` delay_ms after the sample taken at `at_ms` (delay 0: now).
void sampler_apply(uint16_t counts, uint16_t at_ms, uint16_t delay_ms);
uint16_t sampler_overruns();  // samples the main loop did not take before the next one
