// The control task (main-loop context): the parameter set in force, the controller, the per-sample
// work (control update, output scheduling, saturation events). It formats no text: the shell turns the
// steps it takes with control_take_sample() into data lines and `status`.
#pragma once
#include <stdint.h>

#include "pscontrol/controller.hpp"
#include "psapp/param_table.hpp"

void control_init(const pscontrol::ParamSet& p);
const pscontrol::ParamSet& control_params();
// Sets one parameter and applies it; anything but Status::ok is the law's refusal (nothing changed). raw
// must be within the parameter's range (param_in_range: the callers check it, and the law does not again).
pscontrol::Status control_set(pscontrol::ParamId id, int32_t raw);
// Replaces the whole set (load, defaults), every value within its range; the same result convention.
pscontrol::Status control_replace(const pscontrol::ParamSet& p);
void control_service();  // call every main-loop pass

// One control step, as the data line shows it (docs/protocol.md) in counts of 5 V / 1024.
struct Sample {
    uint32_t n;       // sample index since boot
    int16_t w, y, u;  // setpoint, plant, output
    int8_t sat;       // output saturation: -1 low, 0 none, +1 high
    uint8_t automatic;  // mode: 1 automatic, 0 manual (the mode byte's bit: no bool made of it)
};
// True once per control step (a step not taken before the next one is replaced by it), with that step.
bool control_take_sample(Sample& s);
