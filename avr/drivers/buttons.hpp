// The buttons S1..S4 on PC0..PC3, shared with the LCD's data lines (board_map.hpp): read between LCD
// writes, when lcd.cpp has left the lines inputs with pull-ups (a pressed button reads low). Debounced
// (two readings alike, 8 ms apart) and repeated while held, stepped every 8 ms by the panel.
#pragma once
#include <stdint.h>

enum Button : uint8_t { kMenu = 1 << 0, kMinus = 1 << 1, kPlus = 1 << 2, kOk = 1 << 3 };  // S1..S4

// One reading (every 8 ms): returns the buttons that act now: each new press once, and a held MINUS or
// PLUS again after 0.5 s, then every 0.1 s.
uint8_t buttons_step();
uint8_t buttons_repeats();  // repeats of the held MINUS/PLUS so far, up to 24 (0 for a press): for accelerating
