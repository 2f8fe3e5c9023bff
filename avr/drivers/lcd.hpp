// The MiniMEXLE's 2 x 16 HD44780 LCD, 4-bit and write only (board_map.hpp): a byte is two nibbles
// strobed with E; nothing here waits for the display. The caller spaces the writes (>= 37 us apart, the
// power-on sequence's 4.1 ms and 100 us: app/panel.cpp steps them on the 1 ms tick). The data lines
// are shared with the buttons: after each nibble they are left as inputs with pull-ups, E low, so that
// buttons_step() can read them at any time between writes.
#pragma once
#include <stdint.h>

void lcd_init();                         // RS and E outputs (low), the data lines inputs with pull-ups
void lcd_nibble(uint8_t n);              // the low 4 bits of n, RS as the last lcd_write left it (0 at init)
void lcd_write(uint8_t b, bool data);    // a command (data false) or a character
