#include "text.hpp"

#include <avr/pgmspace.h>

#include "../drivers/uart.hpp"
#include "pscontrol/flash_data.hpp"
#include "psapp/param_table.hpp"

#if PSC_PANEL
char* g_text_to;

// In assembler: the UART's function reached by a jump (the compiler's RCALL + RET: 2 B more); only the
// pointer's high byte tested (line_to_uart() clears only that one)
__attribute__((naked, noinline, noclone)) void line_c(char) {
    asm("lds r30, %0\n\t"
        "lds r31, %0+1\n\t"
        "tst r31\n\t"
        "breq 1f\n\t"
        "st Z+, r24\n\t"
        "sts %0, r30\n\t"
        "sts %0+1, r31\n\t"
        "ret\n"
        "1: rjmp %x1" ::"i"(&g_text_to), "i"(uart_put));
}
#else
void line_c(char c) { uart_put(c); }
#endif
// what line_c calls in the end (the UART's own function without the panel: no extra hop)
#if PSC_PANEL
#define line_c_function line_c
#else
#define line_c_function uart_put
#endif

// In assembler (28 B, the compiler's 30): LPM Z+, the pointer kept in Y across line_c.
__attribute__((naked, noinline, noclone)) const char* line_P(const char*) {
    asm("push r28\n\t"
        "push r29\n\t"
        "movw r30, r24\n"
        "1: lpm r24, Z+\n\t"
        "movw r28, r30\n\t"
        "tst r24\n\t"
        "breq 2f\n\t"
        "rcall %x0\n\t"
        "movw r30, r28\n\t"
        "rjmp 1b\n"
        "2: movw r24, r28\n\t"  // after the NUL: the next of "\0"-separated strings
        "pop r29\n\t"
        "pop r28\n\t"
        "ret" ::"i"(line_c_function));
}

// The digits of u, the highest first, `point` of them after a '.': a recursion a digit (<= 10 deep)
// writes them in order straight to the line (no buffer to fill, turn round and copy). In assembler
// (68 B, the compiler's 78): the digit waits on the stack, `point` in r29, and the line_c after the last
// digit is a jump. u in r22..r25, point in r20 (the C calling convention); noclone: no copy of it with
// the arguments elsewhere.
__attribute__((naked, noinline, noclone)) static void put_digits(uint32_t, int8_t) {
    asm("push r29\n\t"
        "mov r29, r20\n\t"
        // u /= 10 bitwise (pscontrol::div10), the remainder in r18
        "ldi r19, 32\n\t"
        "clr r18\n"
        "1: lsl r22\n\t"
        "rol r23\n\t"
        "rol r24\n\t"
        "rol r25\n\t"
        "rol r18\n\t"
        "cpi r18, 10\n\t"
        "brcs 2f\n\t"
        "subi r18, 10\n\t"
        "ori r22, 1\n"
        "2: dec r19\n\t"
        "brne 1b\n\t"
        "subi r18, -48\n\t"  // + '0'
        "push r18\n\t"
        // the higher digits first: while u is not 0, or a digit before the point is missing ("0.037")
        "cp r22, __zero_reg__\n\t"
        "cpc r23, __zero_reg__\n\t"
        "cpc r24, __zero_reg__\n\t"
        "cpc r25, __zero_reg__\n\t"
        "brne 3f\n\t"
        "cp __zero_reg__, r29\n\t"
        "brge 4f\n"
        "3: mov r20, r29\n\t"
        "dec r20\n\t"
        "rcall %x0\n"
        "4: cpi r29, 1\n\t"
        "brne 5f\n\t"
        "ldi r24, 46\n\t"  // '.'
        "rcall %x1\n"
        "5: pop r24\n\t"
        "pop r29\n\t"
        "rjmp %x1" ::"i"(put_digits), "i"(line_c_function));
}

void line_fixed(uint32_t v, uint8_t decimals) { put_digits(v, int8_t(decimals)); }

void line_u(uint32_t v) { put_digits(v, 0); }

// With -mcall-prologues GCC makes no tail calls (RCALL + RET where RJMP would do): the shortest of the
// primitives are written out with theirs, each 2 B smaller.
__attribute__((naked, noinline, noclone)) void line_u16(uint16_t) {
    // put_digits(v, 0): v zero-extended into r22..r25, point 0 in r20
    asm("movw r22, r24\n\t"
        "ldi r24, 0\n\t"
        "ldi r25, 0\n\t"
        "ldi r20, 0\n\t"
        "rjmp %x0" ::"i"(put_digits));
}

// the zero extension once here, not at each caller's LDI (2 B a call)
__attribute__((naked, noinline, noclone)) void line_u8(uint8_t) {
    asm("ldi r25, 0\n\t"
        "rjmp %x0" ::"i"(line_u16));
}

void line_i(int16_t v) {
    uint16_t u = uint16_t(v);
    if (v < 0) {
        line_c('-');
        u = uint16_t(-u);
    }
    line_u16(u);
}

__attribute__((naked, noinline, noclone)) void line_space() {
    asm("ldi r24, 32\n\t"  // ' '
        "rjmp %x0" ::"i"(line_c_function));
}

static const char kErr[] PROGMEM = "err ";
__attribute__((naked, noinline, noclone)) void line_err(uint8_t) {
    // the code kept on the stack across line_P (no callee-saved register to save and restore)
    asm("push r24\n\t"
        "ldi r24, lo8(%0)\n\t"
        "ldi r25, hi8(%0)\n\t"
        "rcall %x1\n\t"
        "pop r24\n\t"
        "rjmp %x2" ::"i"(kErr), "i"(line_P), "i"(line_u8));
}

__attribute__((naked, noinline, noclone)) void line_end() {
    asm("ldi r24, 13\n\t"
        "rcall %x0\n\t"
        "ldi r24, 10\n\t"
        "rjmp %x0" ::"i"(line_c_function));
}
