#include "pscontrol/coefficients.hpp"

#include "pscontrol/fixed_point.hpp"
#include "pscontrol/flash_data.hpp"

namespace pscontrol {
namespace {

// Code size matters on the ATmega88 (all five laws share 6 KB with the application): the 64-bit
// arithmetic lives in term() alone, one design and one check serve every law, the rest is 32-bit.
//
// Headroom in 32 bits: a law is safe when 2^26 + 1024 * sum(|q_i| * m_i) <= 2^31 - 1, where q_i are
// its Q16 coefficients and m_i how many full-scale errors (1024 counts) each multiplies in the worst
// case. That is sum(|q_i| * m_i) <= kHeadroom.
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

// |q| * m added to a running sum; saturates at kHeadroom + 1 so the caller only compares.
uint32_t add_weighted(uint32_t sum, int32_t q, uint8_t m) {
    uint32_t a = uint32_t(abs32(q));
    if (a > kHeadroom) return kHeadroom + 1;
    sum += a * m;
    return sum > kHeadroom ? kHeadroom + 1 : sum;
}

bool is_recursive(Algorithm a) { return a == Algorithm::bilinear_pi || a == Algorithm::bilinear_pid; }
bool has_derivative(Algorithm a) { return a == Algorithm::euler_pid || a == Algorithm::bilinear_pid; }

}  // namespace

Status check(Algorithm a, const Coefficients& c) {
    // How many full-scale errors each of k0, k1, k2 can multiply (see kHeadroom):
    //   ps        m + kp (e - e1) + ki e1              kp 2, ki 1
    //   euler     1024 + 2 (|kp| + 2 |kd|) + |ki|        kp 2, ki 1, kd 4  (the ARW bounds I by P)
    //   recursive a1 u1 + a2 u2 + b0 e + b1 e1 + b2 e2   1 each, plus the past outputs
    static const uint8_t kWeights[3][3] PSC_FLASH = {{2, 1, 0}, {2, 1, 4}, {1, 1, 1}};
    const uint8_t kind = a == Algorithm::ps ? 0 : is_recursive(a) ? 2 : 1;
    // coefficients the law does not have must be zero
    const bool no_k2 = a == Algorithm::ps || a == Algorithm::euler_pi || a == Algorithm::bilinear_pi;
    if ((no_k2 && c.k2) || (kind != 2 && c.a1) || (a != Algorithm::bilinear_pid && c.a2))
        return Status::coefficients_invalid;
    uint32_t w = 0;
    if (kind == 2) {
        // z^2 + c1 z + c0 with c1 = -a1, c0 = -a2. Jury's conditions for roots in the closed unit disk,
        // |c0| <= 1 and |c1| <= 1 + c0, plus: no repeated root on the circle (|c1| = 2 with c0 = 1).
        const int8_t c1 = int8_t(-c.a1), c0 = int8_t(-c.a2);
        const int8_t ac1 = c1 < 0 ? int8_t(-c1) : c1, ac0 = c0 < 0 ? int8_t(-c0) : c0;
        if (ac0 > 1 || ac1 > 1 + c0 || (c0 == 1 && ac1 == 2)) return Status::unstable_recursion;
        // |u(n-1)|, |u(n-2)| <= 1024 each count once per unit of |a| (one of them is in kHeadroom)
        const uint8_t a_sum = uint8_t(ac1 + ac0);
        if (a_sum > 1) w = uint32_t(a_sum - 1) * uint32_t(kQ16One);
    }
    const int32_t k[3] = {c.k0, c.k1, c.k2};
    for (uint8_t i = 0; i < 3; ++i) w = add_weighted(w, k[i], psc_flash_byte(&kWeights[kind][i]));
    return w <= kHeadroom ? Status::ok : Status::gain_too_high;
}

Status design(Algorithm a, const ControllerParams& p, Coefficients& out) {
    Status s = check_ranges(p);
    if (s != Status::ok) return s;
    const int32_t kp = term(p.kp_milli, 1, 1, 24);                               // K_P, Q24
    const int32_t ki2 = p.ti_ms ? term(p.kp_milli, p.ts_ms, p.ti_ms, 23) : 0;     // Ki', Q24
    const int32_t kd2 = has_derivative(a) ? term(p.kp_milli, p.td_ms, p.ts_ms, 25) : 0;  // Kd', Q24
    if (kp == kTermCap || ki2 == kTermCap || kd2 == kTermCap) return Status::gain_too_high;
    Coefficients c = {0, 0, 0, 0, 0};
    if (!is_recursive(a)) {
        // ps: m += kp (e - e1) + ki e1;  euler: u = kp e + I + kd (e - e1), I += ki e
        c.k0 = to_q16_from(kp, 24);
        c.k1 = to_q16_from(2 * ki2, 24);  // ki = K_P T_s / T_I = 2 Ki'
        c.k2 = to_q16_from(kd2, 25);      // kd = K_P T_D / T_s = Kd' / 2
    } else if (!has_derivative(a)) {
        // Eq. 20: b0 = Kp + Ki', b1 = -Kp + Ki'
        c.a1 = 1;
        c.k0 = to_q16_from(kp + ki2, 24);
        c.k1 = to_q16_from(ki2 - kp, 24);
    } else {
        // Eq. 21: b0 = Kp + Ki' + Kd', b1 = 2 Ki' - 2 Kd', b2 = -Kp + Ki' + Kd'
        c.a2 = 1;
        c.k0 = to_q16_from(kp + ki2 + kd2, 24);
        c.k1 = to_q16_from(2 * (ki2 - kd2), 24);
        c.k2 = to_q16_from(ki2 + kd2 - kp, 24);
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

Status check_ps(const PsCoefficients& c) { return check(Algorithm::ps, to_unified(c)); }
Status check_euler(const EulerCoefficients& c) { return check(Algorithm::euler_pid, to_unified(c)); }
Status check_recursive(const RecursiveCoefficients& c) { return check(Algorithm::bilinear_pid, to_unified(c)); }

}  // namespace pscontrol
