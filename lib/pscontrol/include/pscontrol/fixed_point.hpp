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

// Through uint16_t: the count becomes the upper half as is (no sign extension code on the AVR). On the
// AVR a MOVW and two CLR (avr-gcc 5.4 makes six instructions of the shift); a constant still folds.
inline int32_t to_q16(int16_t counts) {
#if defined(__AVR__)
    if (!__builtin_constant_p(counts)) {
        int32_t q;
        asm("movw %C0, %A1\n\tclr %A0\n\tclr %B0" : "=&r"(q) : "r"(counts));
        return q;
    }
#endif
    return int32_t(uint32_t(uint16_t(counts)) << kFracBits);
}

// Round a Q16 value to the nearest count (ties up). Arithmetic right shift of a negative int32 is what
// both avr-gcc and g++ do (implementation-defined in C++14, documented by GCC).
// On the AVR the upper half plus bit 15 (SBRC, ADIW: the compiler adds 0x8000 to all four bytes).
inline int16_t round_q16(int32_t q) {
#if defined(__AVR__)
    if (!__builtin_constant_p(q)) {
        uint16_t r = uint16_t(uint32_t(q) >> 16);
        asm("sbrc %1, 7\n\tadiw %0, 1" : "+w"(r) : "r"(uint8_t(uint32_t(q) >> 8)));
        return int16_t(r);
    }
#endif
    return int16_t((q + (kQ16One / 2)) >> kFracBits);
}
// round_q16 of a value in memory: on the AVR only the three bytes it needs are loaded (the compiler
// loads a 32-bit value whole, into registers it then has to save).
inline int16_t round_q16_at(const int32_t& q) {
#if defined(__AVR__)
    const uint8_t* b = reinterpret_cast<const uint8_t*>(&q);  // little-endian
    uint16_t r = uint16_t(b[2] | (b[3] << 8));
    asm("sbrc %1, 7\n\tadiw %0, 1" : "+w"(r) : "r"(b[1]));
    return int16_t(r);
#else
    return round_q16(q);
#endif
}

inline int32_t clamp32(int32_t v, int32_t lo, int32_t hi) { return v < lo ? lo : (v > hi ? hi : v); }
inline int16_t clamp16(int16_t v, int16_t lo, int16_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

// Clamp to +-kSignalMax with one unsigned comparison on the (common) in-range path.
inline int16_t clamp_signal(int16_t v) {
    if (uint16_t(v + kSignalMax) > uint16_t(2 * kSignalMax)) return v < 0 ? int16_t(-kSignalMax) : kSignalMax;
    return v;
}

// The control error w - y, clamped to +-limit (kSignalMax, or the smaller clamp a law with high gains
// needs: coefficients.hpp, e_max) so that the headroom checks hold for any input. For inputs within
// +-kSignalMax (the ADC's and the PWM's counts) that is clamp(w - y); beyond, the exact difference is
// clamped (one clamp instead of three saves bytes on the AVR). int is 16 bits on the AVR: a difference
// beyond int16 (operands of different signs, result of the subtrahend's sign) saturates.
// 0 <= limit <= kSignalMax.
inline int16_t control_error(int16_t w, int16_t y, int16_t limit) {
#if defined(__AVR__)
    // The same on the AVR's flags: V after the subtraction is the overflow, S (N xor V) the sign of the
    // exact difference; 18 instructions where the compiler makes about 30.
    int16_t e = w, lo;
    asm("movw %A[lo], %A[lim]\n\t"  // lo = -limit
        "com  %B[lo]\n\t"
        "neg  %A[lo]\n\t"
        "sbci %B[lo], 0xFF\n\t"
        "sub  %A[e], %A[y]\n\t"
        "sbc  %B[e], %B[y]\n\t"
        "brvs 1f\n\t"  // beyond int16: saturate by the exact sign
        "cp   %A[lim], %A[e]\n\t"
        "cpc  %B[lim], %B[e]\n\t"
        "brlt 2f\n\t"  // limit < e
        "cp   %A[e], %A[lo]\n\t"
        "cpc  %B[e], %B[lo]\n\t"
        "brlt 3f\n\t"  // e < -limit
        "rjmp 4f\n"
        "1:  brlt 3f\n"
        "2:  movw %A[e], %A[lim]\n\t"
        "rjmp 4f\n"
        "3:  movw %A[e], %A[lo]\n"
        "4:"
        : [e] "+r"(e), [lo] "=&d"(lo)
        : [y] "r"(y), [lim] "r"(limit));
    return e;
#else
    const int16_t d = int16_t(uint16_t(w) - uint16_t(y));
    if (((w ^ y) & (w ^ d)) < 0) return w < 0 ? int16_t(-limit) : limit;
    return d > limit ? limit : d < -limit ? int16_t(-limit) : d;
#endif
}

inline int32_t abs32(int32_t v) { return v < 0 ? -v : v; }

// acc += c x for coefficient c (Q16) and signal x (counts), c and x read through the pointers, which
// step to the next ones (the kernel walks b0..b2 and e(n)..e(n-2)). The laws' headroom checks guarantee
// the result fits int32. On the AVR: the seven byte products of the low 32 bits are added straight into
// acc (MULSU for x's signed high byte), with few enough registers that the kernel needs no call-saved
// ones; about 45 cycles and 64 bytes, one copy for every law. The bench image checks it against the
// host build on every update.
__attribute__((always_inline)) inline void mac_q16(int32_t& acc, const int32_t*& c, const int16_t*& x) {
#if defined(__AVR__) && defined(__AVR_HAVE_MUL__)
    uint8_t t, xl, xh, zero;
    asm volatile(
        "ld   %[xl], %a[x]+\n\t"
        "ld   %[xh], %a[x]+\n\t"
        "clr  %[z]\n\t"
        "ld   %[t], %a[c]+\n\t"    // c0
        "mul  %[t], %[xl]\n\t"     // c0 x0 at byte 0
        "add  %A[acc], r0\n\t"
        "adc  %B[acc], r1\n\t"
        "adc  %C[acc], %[z]\n\t"
        "adc  %D[acc], %[z]\n\t"
        "mulsu %[xh], %[t]\n\t"    // c0 x1 at byte 1, signed: its sign extends into byte 3
        "sbrc r1, 7\n\t"
        "dec  %D[acc]\n\t"
        "add  %B[acc], r0\n\t"
        "adc  %C[acc], r1\n\t"
        "adc  %D[acc], %[z]\n\t"
        "ld   %[t], %a[c]+\n\t"    // c1
        "mul  %[t], %[xl]\n\t"     // c1 x0 at byte 1
        "add  %B[acc], r0\n\t"
        "adc  %C[acc], r1\n\t"
        "adc  %D[acc], %[z]\n\t"
        "mulsu %[xh], %[t]\n\t"    // c1 x1 at byte 2 (bytes above 3 dropped)
        "add  %C[acc], r0\n\t"
        "adc  %D[acc], r1\n\t"
        "ld   %[t], %a[c]+\n\t"    // c2
        "mul  %[t], %[xl]\n\t"     // c2 x0 at byte 2
        "add  %C[acc], r0\n\t"
        "adc  %D[acc], r1\n\t"
        "mul  %[t], %[xh]\n\t"     // c2 x1 at byte 3 (low byte: sign irrelevant)
        "add  %D[acc], r0\n\t"
        "ld   %[t], %a[c]+\n\t"    // c3
        "mul  %[t], %[xl]\n\t"     // c3 x0 at byte 3
        "add  %D[acc], r0\n\t"
        "clr  r1"
        : [acc] "+r"(acc), [c] "+e"(c), [x] "+e"(x), [t] "=&a"(t), [xl] "=&r"(xl), [xh] "=&a"(xh),
          [z] "=&r"(zero)
        :
        : "r0", "memory");
#else
    acc += *c++ * *x++;
#endif
}

}  // namespace pscontrol
