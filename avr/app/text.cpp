#include "text.hpp"

#include <avr/pgmspace.h>

#include "../drivers/uart.hpp"
#include "pscontrol/flash_data.hpp"
#include "psapp/param_table.hpp"

#if PSC_PANEL
char* g_text_to;

void line_c(char c) {
    if (char* to = g_text_to) {
        *to = c;
        g_text_to = to + 1;
    } else {
        uart_put(c);
    }
}
#else
void line_c(char c) { uart_put(c); }
#endif

const char* line_P(const char* s) {
    for (char c; (c = char(psc_flash_byte(s++))) != 0;) line_c(c);
    return s;
}

// The digits of u, the highest first, `point` of them after a '.': a recursion a digit (<= 10 deep)
// writes them in order straight to the line (no buffer to fill, turn round and copy).
static void put_digits(uint32_t u, int8_t point) {
    const char d = char('0' + pscontrol::div10(u));
    if (u || point > 0) put_digits(u, int8_t(point - 1));  // no leading zeros, but "0.037"
    if (point == 1) line_c('.');
    line_c(d);
}

void line_fixed(uint32_t v, uint8_t decimals) { put_digits(v, int8_t(decimals)); }

void line_u(uint32_t v) { put_digits(v, 0); }

void line_u16(uint16_t v) { put_digits(v, 0); }

void line_i(int16_t v) {
    uint16_t u = uint16_t(v);
    if (v < 0) {
        line_c('-');
        u = uint16_t(-u);
    }
    line_u16(u);
}

void line_err(uint8_t code) {
    line_P(PSTR("err "));
    line_u16(code);
}

void line_end() {
    line_c('\r');
    line_c('\n');
}
