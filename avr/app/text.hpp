// Building one line of text for the UART with as little code as possible (no printf: it would cost
// 1.5 KB of flash): a single line buffer and a cursor, appended to by these calls.
#pragma once
#include <stdint.h>

void line_begin();
void line_P(const char* flash_s);  // a string in flash
void line_s(const char* s);        // a string in RAM
void line_c(char c);
void line_u(uint32_t v);           // decimal
void line_i(int32_t v);
// Ends the line (CR LF) and queues it whole; false (nothing queued) if it does not fit.
bool line_send();
// A data line starts with line_begin_data instead of line_begin: false (drop the data line) while the
// shell holds the line buffer and the TX buffer for a reply it is building or waiting to send, so that
// data lines can never starve the replies (nor the shell, which waits for room, its input).
bool line_begin_data();
void line_hold_data(bool hold);
// How much TX space a line needs to be started by the shell (replies have priority over data lines).
constexpr uint8_t kLineMax = 120;  // the TX buffer holds 127 bytes

// counts of 5 V / 1024 <-> millivolts, rounded
inline uint16_t counts_to_mv(int32_t c) { return uint16_t((c * 5000 + 512) / 1024); }
inline int16_t mv_to_counts(int32_t mv) { return int16_t((mv * 1024 + 2500) / 5000); }
