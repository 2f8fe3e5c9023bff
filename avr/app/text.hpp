// Tiny number formatting for replies and data lines (no printf: it would cost 1.5 KB of flash).
#pragma once
#include <stdint.h>

char* put_u32(char* p, uint32_t v);  // writes decimal digits, returns the end (no terminator)
char* put_i32(char* p, int32_t v);
char* put_str(char* p, const char* s);
char* put_str_P(char* p, const char* flash_s);
// counts of 5 V / 1024 <-> millivolts, rounded
inline uint16_t counts_to_mv(int32_t c) { return uint16_t((c * 5000 + 512) / 1024); }
inline int16_t mv_to_counts(int32_t mv) { return int16_t((mv * 1024 + 2500) / 5000); }
