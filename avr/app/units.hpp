// Counts of 5 V / 1024 (the ADC's and the PWM's LSB) <-> millivolts (the parameters w, m and the text of
// status and data lines), and the one division routine of the application: the firmware's one
// definition, used by the control task and the shell; checked exhaustively against the plain formulas in
// tests/unit/test_param_table.cpp.
#pragma once
#include <stdint.h>

// (a * b + add) / d for d < 2^15 and a quotient below 2^16, the division bit by bit (restoring, on a
// 16-bit remainder): the image links no 32-bit division routine (libgcc's take ~110 B). For parameter
// changes only (16 steps). The C version: the host's muldiv and the compile-time checks.
constexpr uint16_t muldiv_c(uint16_t a, uint16_t b, uint16_t add, uint16_t d) {
    // the remainder (high half, < d) and the quotient bits (low half) shift as one 32-bit number: four
    // shift instructions (as two 16-bit halves the compiler's took 22 B)
    uint32_t n = uint32_t(a) * b + add;
    const uint32_t d16 = uint32_t(d) << 16;
    for (uint8_t i = 0; i < 16; ++i) {
        n <<= 1;  // no carry out: the remainder < d < 2^15
        if (uint16_t(n >> 16) >= d) n = (n - d16) | 1;
    }
    return uint16_t(n);
}

#if defined(__AVR__)
// The same loop in assembler: d subtracted from the upper half only (the compiler made d << 16 in four
// more registers and subtracted all four bytes: 16 B)
__attribute__((noinline)) inline uint16_t muldiv(uint16_t a, uint16_t b, uint16_t add, uint16_t d) {
    uint32_t n = uint32_t(a) * b + add;
    uint8_t i = 16;
    asm("1: lsl %A[n]\n\t"
        "rol %B[n]\n\t"
        "rol %C[n]\n\t"
        "rol %D[n]\n\t"
        "cp %C[n], %A[d]\n\t"
        "cpc %D[n], %B[d]\n\t"
        "brcs 2f\n\t"
        "sub %C[n], %A[d]\n\t"
        "sbc %D[n], %B[d]\n\t"
        "ori %A[n], 1\n"
        "2: dec %[i]\n\t"
        "brne 1b"
        : [n] "+d"(n), [i] "+r"(i)
        : [d] "r"(d));
    return uint16_t(n);
}
#else
constexpr uint16_t muldiv(uint16_t a, uint16_t b, uint16_t add, uint16_t d) { return muldiv_c(a, b, add, d); }
#endif

// counts -> millivolts, (c * 5000 + 512) / 1024 for 0..4364 counts, by muldiv with the common factor 8
// taken out (its own arithmetic took 32 B more; ~250 cycles, a few a data line).
// (uint16_t: the int16_t counts of a Sample without a sign extension to 32 bits at each call)
// millivolts 0..5000 -> counts, (mv * 1024 + 2500) / 5000 with the common factor 4 taken out
#if defined(__AVR__)
// The constants loaded and muldiv jumped to (the compiler makes it a call and a return: 2 B each);
// a, the argument, is already in muldiv's first register pair
__attribute__((naked, noinline)) inline uint16_t counts_to_mv(uint16_t) {
    asm volatile("ldi r22, lo8(625)\n\tldi r23, hi8(625)\n\tldi r20, 64\n\tldi r21, 0\n\t"
                 "ldi r18, 128\n\tldi r19, 0\n\trjmp %x0" ::"i"(muldiv));
}
__attribute__((naked, noinline)) inline int16_t mv_to_counts(uint16_t) {
    asm volatile("ldi r22, 0\n\tldi r23, 1\n\tldi r20, lo8(625)\n\tldi r21, hi8(625)\n\t"
                 "ldi r18, lo8(1250)\n\tldi r19, hi8(1250)\n\trjmp %x0" ::"i"(muldiv));
}
#else
constexpr uint16_t counts_to_mv(uint16_t c) { return muldiv(c, 625, 64, 128); }
constexpr int16_t mv_to_counts(uint16_t mv) { return int16_t(muldiv(mv, 256, 625, 1250)); }
#endif
