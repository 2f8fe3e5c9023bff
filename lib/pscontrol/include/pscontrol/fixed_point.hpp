// Fixed-point conventions shared by every control law (AVR and host).
//
// Signals (w, y, e, u) are int16 "counts" of 5 V / 1024 = 4.8828125 mV: the ADC's LSB and the 10-bit PWM's
// LSB are the same size, so a gain of 1 in counts/count is a gain of 1 in V/V. Inputs and outputs are
// limited to |x| <= kSignalMax (the error is clamped to that range before it enters a law).
//
// Coefficients and controller states are int32 in Q16 (16 fraction bits): a coefficient of 1.0 is 65536,
// an output of 512 counts is 512 * 65536. Products coefficient x signal are exact int32 because every
// law's configure() refuses coefficient sets whose worst-case sum could leave int32 (see headroom checks).
#pragma once
#include <stdint.h>

namespace pscontrol {

constexpr int kFracBits = 16;
constexpr int32_t kQ16One = int32_t(1) << kFracBits;
constexpr int16_t kSignalMax = 1024;                    // counts; 1024 counts = 5.000 V
constexpr int32_t kSignalMaxQ16 = int32_t(kSignalMax) * kQ16One;
constexpr int32_t kInt32Max = 2147483647;

inline int32_t to_q16(int16_t counts) { return int32_t(counts) * kQ16One; }

// Round a Q16 value to the nearest count (ties up). Arithmetic right shift of a negative int32 is what
// both avr-gcc and g++ do (implementation-defined in C++14, documented by GCC).
inline int16_t round_q16(int32_t q) { return int16_t((q + (kQ16One / 2)) >> kFracBits); }

inline int32_t clamp32(int32_t v, int32_t lo, int32_t hi) { return v < lo ? lo : (v > hi ? hi : v); }
inline int16_t clamp16(int16_t v, int16_t lo, int16_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

// Clamp to +-kSignalMax with one unsigned comparison on the (common) in-range path.
inline int16_t clamp_signal(int16_t v) {
    if (uint16_t(v + kSignalMax) > uint16_t(2 * kSignalMax)) return v < 0 ? int16_t(-kSignalMax) : kSignalMax;
    return v;
}

// The control error w - y, clamped to +-kSignalMax so that the headroom checks hold for any input.
// int is 16 bits on the AVR: the operands are clamped first so the difference cannot overflow.
inline int16_t control_error(int16_t w, int16_t y) {
    return clamp_signal(int16_t(clamp_signal(w) - clamp_signal(y)));
}

inline int32_t abs32(int32_t v) { return v < 0 ? -v : v; }

// coefficient (Q16) x signal (counts) -> Q16. The laws' headroom checks guarantee the product fits
// int32. On the AVR this is 7 MUL instructions inline (about 30 cycles) instead of libgcc's
// __mulshisi3 chain (about 57 cycles plus the register saving a call forces); the bench image checks
// it against the host build on every update.
__attribute__((always_inline)) inline int32_t mul_q16(int32_t c, int16_t x) {
#if defined(__AVR__) && defined(__AVR_HAVE_MUL__)
    // Low 32 bits of c * x: byte products of c and (x mod 2^16), then subtract c << 16 when x < 0.
    int32_t r;
    uint8_t zero;
    asm("clr  %[z]\n\t"
        "mul  %A[c], %A[x]\n\t"
        "movw %A[r], r0\n\t"
        "mul  %C[c], %A[x]\n\t"
        "movw %C[r], r0\n\t"
        "mul  %B[c], %A[x]\n\t"
        "add  %B[r], r0\n\t"
        "adc  %C[r], r1\n\t"
        "adc  %D[r], %[z]\n\t"
        "mul  %D[c], %A[x]\n\t"
        "add  %D[r], r0\n\t"
        "mul  %A[c], %B[x]\n\t"
        "add  %B[r], r0\n\t"
        "adc  %C[r], r1\n\t"
        "adc  %D[r], %[z]\n\t"
        "mul  %B[c], %B[x]\n\t"
        "add  %C[r], r0\n\t"
        "adc  %D[r], r1\n\t"
        "mul  %C[c], %B[x]\n\t"
        "add  %D[r], r0\n\t"
        "clr  r1\n\t"
        "sbrs %B[x], 7\n\t"
        "rjmp 1f\n\t"
        "sub  %C[r], %A[c]\n\t"
        "sbc  %D[r], %B[c]\n"
        "1:"
        : [r] "=&r"(r), [z] "=&r"(zero)
        : [c] "r"(c), [x] "r"(x));
    return r;
#else
    return c * x;
#endif
}

}  // namespace pscontrol
