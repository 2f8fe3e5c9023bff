// The operator panel (docs/firmware.md, "The operator panel"): the 2 x 16 LCD and the buttons S1..S4.
// A dashboard (w, y, m in volts, the mode, the saturation) and a screen per parameter, edited through
// control_set() as the shell's `set` is (the same ranges and refusals), and a save screen (the shell's
// `save`). Stepped once a 1 ms tick (the sampler's phase moving on), in the first main-loop pass after
// the tick: at most one LCD byte, a button reading every 8th step, and at most one field of the screen
// (at most one number printed, never in the millisecond of a sampling instant).
#pragma once
#include <stdint.h>

void panel_init();     // the LCD's lines; the LCD's power-on sequence follows in panel_service
void panel_service();  // every main-loop pass
void panel_saved(uint8_t err);  // a save the panel started has ended: 0 written, else the shell's err N
