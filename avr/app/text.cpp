#include "text.hpp"

#include <avr/pgmspace.h>

#include "../drivers/uart.hpp"
#include "pscontrol/param_table.hpp"

namespace {
char g_line[kLineMax + 3];
uint8_t g_n;
bool g_hold;
}  // namespace

void line_begin() { g_n = 0; }

void line_c(char c) {
    if (g_n < kLineMax) g_line[g_n++] = c;
}

void line_P(const char* s) {
    for (char c; (c = char(pgm_read_byte(s))) != 0; ++s) line_c(c);
}

void line_s(const char* s) {
    while (*s) line_c(*s++);
}

void line_u(uint32_t v) {
    char d[12];
    pscontrol::format_decimal(v, 0, d);  // no division: fast enough for T_v = 1 ms
    line_s(d);
}

void line_i(int32_t v) {
    if (v < 0) {
        line_c('-');
        v = -v;
    }
    line_u(uint32_t(v));
}

bool line_send() {
    g_line[g_n] = '\r';
    g_line[g_n + 1] = '\n';
    g_line[g_n + 2] = 0;
    return uart_write(g_line);
}

bool line_begin_data() {
    if (g_hold) return false;  // g_line holds a reply being made
    g_n = 0;
    return true;
}

void line_hold_data(bool hold) { g_hold = hold; }
