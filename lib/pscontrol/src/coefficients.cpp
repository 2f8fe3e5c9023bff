#include "pscontrol/coefficients.hpp"

#include <string.h>

#include "pscontrol/fixed_point.hpp"
#include "pscontrol/flash_data.hpp"

namespace pscontrol {
namespace {

// Code size matters on the ATmega88 (all five laws share 6 KB with the application): one design and
// one check serve every law, in 32-bit arithmetic without a division (no libgcc __udivmodsi4).
//
// Headroom in 32 bits: the kernel (controller.cpp) is safe when 2^26 + 1024 * sum |b_i| <= 2^31 - 1 for
// a first-order recursion (one past output of at most 2^26 in Q16), i.e. sum |b_i| <= kHeadroom.
constexpr uint32_t kHeadroom = (uint32_t(kInt32Max) - uint32_t(kSignalMaxQ16)) / uint32_t(kSignalMax);

// The three physical terms, each rounded once in 23..24 fraction bits and capped at kTermCap (64.0): a
// capped term is refused (design()), and the cap keeps sums of three terms inside int32. Q23, not Q24:
// Bengtsson's heating plant needs K_D' = 2 K_P T_D / T_s = 59 (bilinear PID, T_s = 4.4 s).
//   kp  = K_P                 in Q23   (at most 30: never capped)
//   ki2 = K_P T_s / (2 T_I)   in Q23   (Bengtsson's Ki'; the Euler/PS ki is 2 ki2)
//   kd2 = 2 K_P T_D / T_s     in Q23   (Bengtsson's Kd'; the Euler kd is kd2 / 2), formed in Q24
constexpr uint32_t kTermCap = uint32_t(1) << 29;
static_assert(uint32_t(kKpMilliMax) * (uint64_t(1) << 23) / 1000 < kTermCap, "K_P is never capped");

// a 2^shift / d, rounded half up, or kTermCap if larger; 0 for d = 0 (T_I = 0: no integral action). The
// callers form a = kp_milli num and d = 1000 den (shared between terms: fewer multiplies), both below 2^32
// for every documented range: kp <= 30000 with num = ts <= 10000 or td <= 100000, den * 1000 <= 10^9 <
// 2^30. Restoring long division, bit by bit, of a 2^(shift + 1) (one quotient bit more for the
// rounding): slower than libgcc's division (a few thousand cycles), but a design runs only when a
// parameter changes, and no 32-bit division is linked. No multiply inside: few registers to save (bytes).
__attribute__((noinline)) int32_t term(uint32_t a, uint32_t d, uint8_t shift) {
    if (!d) return 0;
    // x holds the dividend's bits not yet shifted into r, and below them the quotient's bits: one
    // register set for both (bytes). After 32 steps x is the quotient a / d < 3 10^9 / 1000 < 2^22; in the
    // last shift + 1 steps it doubles (plus a bit) and zeros enter r from its top while it stays below
    // 2^30 = 2 kTermCap. Once it reaches that (the quotient only grows) the result is the cap. x gets
    // one quotient bit more than asked for; round half up is then (x + 1) / 2.
#if defined(__AVR__)
    // The loop below in assembly: the compiler's version takes more registers and bytes. The remainder
    // r is __tmp_reg__ and three bytes, so that everything fits the call-used registers (no pushes);
    // j = i - 1 counts 32 + shift .. 0. The result, the cap or (x + 1) / 2, is formed here too.
    // Registers pinned: where a and d come, and the other call-used ones (the allocator's own choice
    // spilled x to the stack).
    register uint32_t x asm("r22") = a;
    register uint32_t dv asm("r18") = d;
    register uint8_t rb asm("r26") = 0;
    register uint8_t rc asm("r27") = 0;
    register uint8_t rd asm("r30") = 0;
    register uint8_t j asm("r31") = uint8_t(32 + shift);
    asm("clr  __tmp_reg__\n"
        "1:  lsl  %A[x]\n\t"
        "rol  %B[x]\n\t"
        "rol  %C[x]\n\t"
        "rol  %D[x]\n\t"
        "rol  __tmp_reg__\n\t"
        "rol  %[rb]\n\t"
        "rol  %[rc]\n\t"
        "rol  %[rd]\n\t"
        "cp   __tmp_reg__, %A[d]\n\t"
        "cpc  %[rb], %B[d]\n\t"
        "cpc  %[rc], %C[d]\n\t"
        "cpc  %[rd], %D[d]\n\t"
        "brlo 2f\n\t"
        "sub  __tmp_reg__, %A[d]\n\t"
        "sbc  %[rb], %B[d]\n\t"
        "sbc  %[rc], %C[d]\n\t"
        "sbc  %[rd], %D[d]\n\t"
        "inc  %A[x]\n"  // bit 0 is clear after the shift: x |= 1
        "2:  cp   %[shift], %[j]\n\t"
        "brlo 3f\n\t"
        "sbrc %D[x], 6\n\t"  // x >= 2 kTermCap in the last shift + 1 steps: the cap
        "rjmp 4f\n"
        "3:  subi %[j], 1\n\t"
        "brcc 1b\n\t"
        "subi %A[x], 0xFF\n\t"  // x + 1
        "sbci %B[x], 0xFF\n\t"
        "sbci %C[x], 0xFF\n\t"
        "sbci %D[x], 0xFF\n\t"
        "rjmp 5f\n"
        "4:  ldi  %A[x], 0\n\t"  // 2 kTermCap
        "ldi  %B[x], 0\n\t"
        "ldi  %C[x], 0\n\t"
        "ldi  %D[x], 0x40\n"
        "5:  lsr  %D[x]\n\t"
        "ror  %C[x]\n\t"
        "ror  %B[x]\n\t"
        "ror  %A[x]"
        : [x] "+d"(x), [rb] "+r"(rb), [rc] "+r"(rc), [rd] "+r"(rd), [j] "+d"(j)
        : [d] "r"(dv), [shift] "r"(shift));
    static_assert(kTermCap == uint32_t(1) << 29, "the cap above");
    return int32_t(x);
#else
    uint32_t x = a, r = 0;
    const uint8_t last = uint8_t(shift + 1);
    for (uint8_t i = uint8_t(33 + shift); i; --i) {
        r <<= 1;  // r < d < 2^30: no overflow
        if (int32_t(x) < 0) r |= 1;
        x <<= 1;
        if (r >= d) {
            r -= d;
            x |= 1;
        }
        if (i <= last && (x & (2 * kTermCap))) return int32_t(kTermCap);
    }
#endif
    return int32_t((x + 1) >> 1);
}

// k x for a 16-bit k. On the AVR libgcc's 16 x 32-bit multiply is called directly: given the product in
// C, LTO sees the parameters as truncated 32-bit values and, depending on what is inlined around it,
// multiplies 32 x 32 bits (__mulsi3, +30 bytes). __muluhisi3 keeps its inputs and clobbers r0 only
// (r1 is cleared on return), so the asm needs no other clobber.
uint32_t times16(uint16_t k, uint32_t x) {
#if defined(__AVR__) && defined(__AVR_HAVE_MUL__)
    register uint16_t a asm("r26") = k;
    register uint32_t b asm("r18") = x;
    register uint32_t r asm("r22");
    asm("%~call __muluhisi3" : "=r"(r) : "r"(a), "r"(b) : "r0");
    return r;
#else
    return uint32_t(k) * x;
#endif
}

// k x for 16-bit k and x: libgcc's 16 x 16-bit multiply, called directly as times16 calls its 16 x 32
// (no zero upper half of x to load or pass). __umulhisi3 keeps its inputs and clobbers r0 only.
uint32_t times16_16(uint16_t k, uint16_t x) {
#if defined(__AVR__) && defined(__AVR_HAVE_MUL__)
    register uint16_t a asm("r26") = k;
    register uint16_t b asm("r18") = x;
    register uint32_t r asm("r22");
    asm("%~call __umulhisi3" : "=r"(r) : "r"(a), "r"(b) : "r0");
    return r;
#else
    return uint32_t(k) * x;
#endif
}

bool is_recursive(Algorithm a) { return a >= Algorithm::bilinear_pi; }

// Every law's coefficients are small-integer combinations, in two stages around the one rounding to
// Q16: out_j = sum_i m[3 j + i] in_i. A table and one loop instead of five sets of 32-bit sums saves
// ~200 bytes on the AVR. Rows 0..4 are the stage of law a (Algorithm order) that mixes anything: the
// sums after the rounding for the PS and Euler laws (whose rounding stage is the diagonal), before it
// for the bilinear ones, which have no other stage (mix() returns the sum of the rounded values too:
// no identity row and no second call for them).
enum Mix : uint8_t { diagonal = 5 };
const int8_t kMix[][9] PSC_FLASH = {
    {1, 0, 1, -1, 1, -2, 0, 0, 1},   // PS:    b0 = kp + kd, b1 = ki - kp - 2 kd, b2 = kd
    {1, 1, 1, -1, 0, -2, 0, 0, 1},   // Euler: b0 = kp + ki + kd, b1 = -kp - 2 kd, b2 = kd  (euler_pi)
    {1, 1, 1, -1, 0, -2, 0, 0, 1},   //                                                      (euler_pid)
    {1, 1, 0, -1, 1, 0, 0, 0, 0},    // eq. 20: b0 = Kp + Ki', b1 = -Kp + Ki'
    {1, 1, 1, 0, 2, -2, -1, 1, 1},   // eq. 21: b0 = Kp + Ki' + Kd', b1 = 2 Ki' - 2 Kd', b2 = -Kp + Ki' + Kd'
    {1, 0, 0, 0, 2, 0, 0, 0, 1},     // diagonal: kp, ki = 2 Ki', kd (kd2 / 2 given), each rounded on its own
};

// out = m in (out and in distinct), each out rounded from Q23 to Q16 (half up) if asked; returns
// sum |out| (the headroom test's sum). The entries are -2 .. 2.
uint32_t mix(uint8_t which, const int32_t* in, int32_t* out, bool to_q16) {
    const int8_t* m = kMix[which];
    uint32_t sum = 0;
    for (uint8_t j = 3; j; --j) {
        int32_t acc = 0;
        const int32_t* x = in;
        for (uint8_t i = 3; i; --i) acc += int16_t(int8_t(psc_flash_byte(m++))) * *x++;  // 16 x 32 bits
        if (to_q16) acc = (acc + 64) >> 7;  // arithmetic shift: floor
        *out++ = acc;
        sum += acc < 0 ? 0u - uint32_t(acc) : uint32_t(acc);
    }
    return sum;
}

// Stability and headroom; design() makes the shape itself, so it calls this part only.
Status check_safe(const Coefficients& c) {
    // Stability of z^2 - a1 z - a2. Jury's conditions for roots in the closed unit disk, |a2| <= 1 and
    // |a1| <= 1 - a2, plus no repeated root on the circle (|a1| = 2, a2 = -1), leave for integers exactly
    // a1, a2 in {-1, 0, 1} without (a1 != 0, a2 = 1): |a1| >= 2 would need both roots at +-1 (repeated),
    // |a2| >= 2 puts a root outside. Test Recursion.JuryRuleAgreesWithNumericRootsForEverySmallIntegerPair.
    if (uint8_t(c.a1 + 1) > 2 || uint8_t(c.a2 + 1) > 2 || (c.a2 == 1 && c.a1)) return Status::unstable_recursion;
    // Headroom: |v| <= |a1| 2^26 + |a2| 2^26 + E (|b0| + |b1| + |b2|), the past outputs being clamped to
    // +-1024 counts and the error to E = e_max = 1024 >> s. kHeadroom already holds one 2^26; a second past
    // output takes 2^26 / 1024 = 1.0 in Q16 at E = 1024. The room, at most kHeadroom << kEShiftMax < 2^26,
    // keeps every partial sum of the test from wrapping.
    uint8_t s = 0;
    while (s < kEShiftMax && c.e_max != kSignalMax >> s) ++s;
    if (c.e_max != kSignalMax >> s) return Status::coefficients_invalid;
    const uint32_t room = (kHeadroom - (c.a1 && c.a2 ? uint32_t(kQ16One) : 0)) << s;
    uint32_t w = 0;
    const int32_t* b = &c.b0;  // b0, b1, b2 in a row
    for (uint8_t i = 3; i; --i, ++b) {
        w += *b < 0 ? 0u - uint32_t(*b) : uint32_t(*b);
        if (w > room) return Status::gain_too_high;
    }
    return Status::ok;
}

}  // namespace

Status check(Algorithm a, const Coefficients& c) {
    // The shape of law a: the PS and Euler laws are velocity forms (a1 = 1, a2 = 0), only the PID laws
    // have an e(n-2) term and only the bilinear PID a u(n-2) term.
    if ((!has_derivative(a) && c.b2) || (a != Algorithm::bilinear_pid && c.a2) || (!is_recursive(a) && c.a1 != 1))
        return Status::coefficients_invalid;
    return check_safe(c);
}

Status design(Algorithm a, const ControllerParams& p, Coefficients& out) {
    const Status s = check_ranges(p);
    return s == Status::ok ? design_in_range(a, p, out) : s;
}

Status design_in_range(Algorithm a, const ControllerParams& p, Coefficients& out) {
    const bool pid = has_derivative(a);
    int32_t t[3], q[3];
    const uint32_t kp_ts = times16_16(p.kp_milli, p.ts_ms), d_ts = times16_16(1000, p.ts_ms);
    t[0] = term(kp_ts, d_ts, 23);                   // K_P = kp T_s / (1000 T_s), Q23 (shares Ki', Kd' products)
    t[1] = term(kp_ts, times16(1000, p.ti_ms), 22);  // Ki' = kp T_s / (1000 T_I) / 2, Q23 (0 for T_I = 0)
    const int32_t kd2 = term(times16(p.kp_milli, pid ? p.td_ms : 0), d_ts, 24);  // Kd' = 2 kp T_D / (1000 T_s)
    // A capped term is not the parameter's value: refused (K_P never reaches the cap). Both terms are at
    // most the cap 2^29, so their OR's top byte tells whether one reached it: one test (bytes).
    static_assert(kTermCap == uint32_t(1) << 29, "the top byte's bits 5..7");
    if (uint8_t(uint32_t(t[1] | kd2) >> 24) >= 0x20) return Status::gain_too_high;
    //   ps, euler_*: kp = K_P, ki = K_P T_s / T_I = 2 Ki', kd = K_P T_D / T_s = Kd' / 2, each rounded
    //     once, then u(n) = u(n-1) + kp (e - e1) + kd (e - 2 e1 + e2) + ki e1 (PS: forward rectangle,
    //     eq. 4) or + ki e (Euler: backward, eq. 8/9 differenced): b0..b2 are exact sums of those.
    //   bilinear_*: b0..b2 are the sums of eq. 20 / 21 in Q23, each rounded once.
    // kd2 / 2 in Q23 rounds as kd2 in Q24 would: floor((x + 128) / 256) = floor((floor(x / 2) + 64) / 128).
    // The sums are below 2^31 (terms below the cap 2^29, table entries <= 2 in magnitude, at most 4 per
    // row with opposite signs where two are 2), the shape's a1, a2 are stable (check_safe's Jury rule), so
    // the headroom is all there is left to test.
    const bool recursive = is_recursive(a);
    t[2] = recursive ? kd2 : kd2 >> 1;
    Coefficients c;
    uint32_t sum;
    if (recursive) {
        sum = mix(uint8_t(a), t, &c.b0, true);
    } else {
        mix(diagonal, t, q, true);
        sum = mix(uint8_t(a), q, &c.b0, false);
    }
    // Gains too high for a full-range error (Bengtsson's heating plant needs K_P ~ 22..29): halve the
    // error clamp until the worst case fits, as long as K_P at the clamp still drives the output two full
    // ranges past a limit, K_P (1024 >> s) >= 2048, i.e. K_P >= 2^(s + 1), t[0] >= 2^(24 + s) in Q23.
    // Beyond the clamp the law is then saturated either way; within it, it is exact. s <= 4 (kEShiftMax):
    // K_P <= 30 < 2^5.
    // (shifts by one bit: a variable 32-bit shift is a loop on the AVR)
    int16_t e_max = kSignalMax;
    uint32_t room = kHeadroom;
    uint8_t kp_whole = uint8_t(uint32_t(t[0]) >> 24);  // floor(K_P / 2) (Q23), then floor(K_P / 2^(s + 1))
    while (sum > room) {
        room <<= 1;
        e_max >>= 1;
        if (!(kp_whole >>= 1)) return Status::gain_too_high;
    }
    c.e_max = e_max;
    c.a1 = 1;
    c.a2 = 0;
    if (a == Algorithm::bilinear_pid) {
        c.a1 = 0;
        c.a2 = 1;
    }
    out = c;
    return Status::ok;
}

Status design_ps(const ControllerParams& p, PsCoefficients& out) {
    Coefficients c;
    Status s = design(Algorithm::ps, p, c);
    if (s == Status::ok) from_unified(c, out);
    return s;
}

Status design_euler(const ControllerParams& p, bool with_derivative, EulerCoefficients& out) {
    Coefficients c;
    Status s = design(with_derivative ? Algorithm::euler_pid : Algorithm::euler_pi, p, c);
    if (s == Status::ok) from_unified(c, out);
    return s;
}

Status design_bilinear(const ControllerParams& p, bool with_derivative, RecursiveCoefficients& out) {
    Coefficients c;
    Status s = design(with_derivative ? Algorithm::bilinear_pid : Algorithm::bilinear_pi, p, c);
    if (s == Status::ok) from_unified(c, out);
    return s;
}

Status check_recursive(const RecursiveCoefficients& c) { return check(Algorithm::bilinear_pid, to_unified(c)); }

}  // namespace pscontrol
