// The control task (main-loop context): the parameter set in force, the controller, the per-sample
// work (control update, output scheduling, saturation events, data lines).
#pragma once
#include <stdint.h>

#include "pscontrol/controller.hpp"
#include "pscontrol/param_table.hpp"

void control_init(const pscontrol::ParamSet& p);
const pscontrol::ParamSet& control_params();
// Sets one parameter and applies it; anything but Status::ok is the law's refusal (nothing changed).
pscontrol::Status control_set(pscontrol::ParamId id, int32_t raw);
// Replaces the whole set (load, defaults); the same result convention.
pscontrol::Status control_replace(const pscontrol::ParamSet& p);
void control_service();  // call every main-loop pass
void control_set_log_every(uint16_t n);  // 0 = off

struct ControlStatus {
    uint32_t n;
    int16_t w, y, u;  // counts
    int8_t sat;
    pscontrol::Mode mode;
    uint16_t log_dropped;
};
ControlStatus control_status();
