#include "text.hpp"

#include <avr/pgmspace.h>

char* put_u32(char* p, uint32_t v) {
    char d[10];
    uint8_t n = 0;
    do {
        d[n++] = char('0' + v % 10);
        v /= 10;
    } while (v);
    while (n) *p++ = d[--n];
    return p;
}

char* put_i32(char* p, int32_t v) {
    if (v < 0) {
        *p++ = '-';
        return put_u32(p, uint32_t(-v));
    }
    return put_u32(p, uint32_t(v));
}

char* put_str(char* p, const char* s) {
    while (*s) *p++ = *s++;
    return p;
}

char* put_str_P(char* p, const char* s) {
    for (char c; (c = char(pgm_read_byte(s))) != 0; ++s) *p++ = c;
    return p;
}
