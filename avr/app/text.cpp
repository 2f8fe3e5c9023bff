#include "text.hpp"

#include <avr/pgmspace.h>

#include "../drivers/uart.hpp"

namespace {
char g_line[kLineMax + 3];
uint8_t g_n;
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
    char d[10];
    uint8_t n = 0;
    do {
        d[n++] = char('0' + v % 10);
        v /= 10;
    } while (v);
    while (n) line_c(d[--n]);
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
