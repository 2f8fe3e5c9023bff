#include "pscontrol/coefficients.hpp"

#include "pscontrol/fixed_point.hpp"

namespace pscontrol {
namespace {

// Code size matters on the ATmega88 (all five laws share 6 KB with the application): the 64-bit
// arithmetic lives in term() alone, one design and one check serve every law, the rest is 32-bit.
//
// Headroom in 32 bits: the kernel (controller.cpp) is safe when 2^26 + 1024 * sum |b_i| <= 2^31 - 1 for
// a first-order recursion (one past output of at most 2^26 in Q16), i.e. sum |b_i| <= kHeadroom.
constexpr uint32_t kHeadroom = (uint32_t(kInt32Max) - uint32_t(kSignalMaxQ16)) / uint32_t(kSignalMax);

// The three physical terms, each rounded once in 24..25 fraction bits and capped at kTermCap: a
// term above the cap makes its coefficient exceed kHeadroom, and the cap keeps sums of three terms
// inside int32.
//   kp  = K_P                 in Q24
//   ki2 = K_P T_s / (2 T_I)   in Q24   (Bengtsson's Ki'; the Euler/PS ki is 2 ki2)
//   kd2 = 2 K_P T_D / T_s     in Q24   (Bengtsson's Kd'; the Euler kd is kd2 / 2), formed in Q25
constexpr int32_t kTermCap = int32_t(1) << 29;
static_assert((uint64_t(kHeadroom) << 8) < uint64_t(kTermCap), "cap below headroom");

// kp_milli * num * 2^shift / (1000 * den), rounded to nearest, or kTermCap if larger. 32-bit only (the
// AVR's 64-bit division alone would cost 600 bytes): kp_milli * num fits 32 bits for every documented
// range (kp <= 30000 with num = ts <= 10000 or td <= 100000), den * 1000 <= 10^9, and the quotient is
// built bit by bit by restoring division while the shift is applied.
int32_t term(uint16_t kp_milli, uint32_t num, uint32_t den, uint8_t shift) {
    const uint32_t a = uint32_t(kp_milli) * num;
    const uint32_t d = 1000u * den;
    uint32_t q = a / d, r = a % d;
    if (q >= uint32_t(kTermCap)) return kTermCap;
    while (shift--) {
        q <<= 1;
        r <<= 1;  // r < d <= 10^9 < 2^30: no overflow
        if (r >= d) {
            r -= d;
            q |= 1;
        }
        if (q >= uint32_t(kTermCap)) return kTermCap;
    }
    if (r >= d - r) ++q;  // round half up: 2r >= d
    return q >= uint32_t(kTermCap) ? kTermCap : int32_t(q);
}

// Q(frac) -> Q16, round half up (arithmetic shift: floor, the same on the host).
int32_t to_q16_from(int32_t v, uint8_t frac) {
    const uint8_t drop = uint8_t(frac - kFracBits);
    return (v + (int32_t(1) << (drop - 1))) >> drop;
}

// |q| added to a running sum; saturates at kHeadroom + 1 so the caller only compares. Out of line: three
// inline copies cost 60 bytes more on the AVR.
__attribute__((noinline)) uint32_t add_abs(uint32_t sum, int32_t q) {
    const uint32_t a = uint32_t(abs32(q));
    if (a > kHeadroom) return kHeadroom + 1;
    sum += a;
    return sum > kHeadroom ? kHeadroom + 1 : sum;
}

bool is_recursive(Algorithm a) { return a == Algorithm::bilinear_pi || a == Algorithm::bilinear_pid; }
bool has_derivative(Algorithm a) { return a == Algorithm::euler_pid || a == Algorithm::bilinear_pid; }

}  // namespace

Status check(Algorithm a, const Coefficients& c) {
    // The shape of law a: the PS and Euler laws are velocity forms (a1 = 1, a2 = 0), only the PID laws
    // have an e(n-2) term and only the bilinear PID a u(n-2) term.
    if ((!has_derivative(a) && c.b2) || (a != Algorithm::bilinear_pid && c.a2) || (!is_recursive(a) && c.a1 != 1))
        return Status::coefficients_invalid;
    // Stability of z^2 - a1 z - a2. Jury's conditions for roots in the closed unit disk, |a2| <= 1 and
    // |a1| <= 1 - a2, plus no repeated root on the circle (|a1| = 2, a2 = -1), leave for integers exactly
    // a1, a2 in {-1, 0, 1} without (a1 != 0, a2 = 1): |a1| >= 2 would need both roots at +-1 (repeated),
    // |a2| >= 2 puts a root outside. Test Recursion.JuryRuleAgreesWithNumericRootsForEverySmallIntegerPair.
    if (uint8_t(c.a1 + 1) > 2 || uint8_t(c.a2 + 1) > 2 || (c.a2 == 1 && c.a1)) return Status::unstable_recursion;
    // Headroom: |v| <= |a1| 2^26 + |a2| 2^26 + 1024 (|b0| + |b1| + |b2|), the past outputs being clamped to
    // +-1024 counts. kHeadroom already holds one 2^26; a second past output takes 2^26 / 1024 = 1.0 in Q16.
    uint32_t w = c.a1 && c.a2 ? uint32_t(kQ16One) : 0;
    w = add_abs(w, c.b0);
    w = add_abs(w, c.b1);
    w = add_abs(w, c.b2);
    return w <= kHeadroom ? Status::ok : Status::gain_too_high;
}

Status design(Algorithm a, const ControllerParams& p, Coefficients& out) {
    Status s = check_ranges(p);
    if (s != Status::ok) return s;
    const int32_t kp = term(p.kp_milli, 1, 1, 24);                               // K_P, Q24
    const int32_t ki2 = p.ti_ms ? term(p.kp_milli, p.ts_ms, p.ti_ms, 23) : 0;     // Ki', Q24
    const int32_t kd2 = has_derivative(a) ? term(p.kp_milli, p.td_ms, p.ts_ms, 25) : 0;  // Kd', Q24
    // A capped term needs no test of its own: every law has a coefficient of at least that term's size
    // (b0 holds K_P, K_I', K_D' with + signs, the Euler b1 and b2 hold kp and kd, and for the PS
    // |b0| + |b1| >= ki), and the cap is above kHeadroom, so check() refuses the set; the sums of
    // capped terms stay below 2^31.
    Coefficients c = {0, 0, 0, 1, 0};
    if (!is_recursive(a)) {
        // kp = K_P, ki = K_P T_s / T_I = 2 Ki', kd = K_P T_D / T_s = Kd' / 2, each rounded once; then
        //   u(n) = u(n-1) + kp (e - e1) + kd (e - 2 e1 + e2) + ki e1 (PS: forward rectangle, eq. 4)
        //                                                    or ki e  (Euler: backward, eq. 8/9 differenced)
        const int32_t kp16 = to_q16_from(kp, 24), ki16 = to_q16_from(2 * ki2, 24), kd16 = to_q16_from(kd2, 25);
        c.b0 = kp16 + kd16;
        c.b1 = -kp16 - 2 * kd16;
        c.b2 = kd16;
        if (a == Algorithm::ps) c.b1 += ki16;
        else c.b0 += ki16;
    } else {
        // Eq. 20 (kd2 = 0): b0 = Kp + Ki', b1 = -Kp + Ki'
        // Eq. 21: b0 = Kp + Ki' + Kd', b1 = 2 Ki' - 2 Kd', b2 = -Kp + Ki' + Kd'
        const bool pid = has_derivative(a);
        c.b0 = to_q16_from(kp + ki2 + kd2, 24);
        c.b1 = to_q16_from(pid ? 2 * (ki2 - kd2) : ki2 - kp, 24);
        if (pid) {
            c.a1 = 0;
            c.a2 = 1;
            c.b2 = to_q16_from(ki2 + kd2 - kp, 24);
        }
    }
    s = check(a, c);
    if (s == Status::ok) out = c;
    return s;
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
