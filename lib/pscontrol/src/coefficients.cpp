#include "pscontrol/coefficients.hpp"

#include "pscontrol/fixed_point.hpp"

namespace pscontrol {
namespace {

// Code size matters on the ATmega88 (all five laws share 6 KB with the application), so the 64-bit
// arithmetic lives in term_q24() alone and everything else is 32-bit.
//
// Headroom in 32 bits: a law is safe when 2^26 + 1024 * sum(|q_i| * m_i) <= 2^31 - 1, where q_i are
// its Q16 coefficients and m_i how many full-scale errors (1024 counts) each multiplies in the worst
// case. That is sum(|q_i| * m_i) <= kHeadroom.
constexpr uint32_t kHeadroom = (uint32_t(kInt32Max) - uint32_t(kSignalMaxQ16)) / uint32_t(kSignalMax);

// Terms are formed in Q24 and capped: any term above kTermCap makes its coefficient exceed kHeadroom,
// so the cap keeps sums of three terms inside int32 and signals "gain too high".
constexpr int kTermBits = 24;
constexpr int32_t kTermCap = int32_t(1) << 29;
static_assert(uint64_t(kHeadroom) << (kTermBits - kFracBits) < uint64_t(kTermCap), "cap below headroom");

// kp_milli * num * 2^shift / (1000 * den), rounded to nearest, or kTermCap if larger.
__attribute__((noinline)) int32_t term_q24(uint16_t kp_milli, uint32_t num, uint32_t den, uint8_t shift) {
    uint64_t n = uint64_t(uint32_t(kp_milli) * uint64_t(num)) << shift;
    uint64_t q = div_round_u64(n, uint64_t(1000) * den);
    return q >= uint64_t(kTermCap) ? kTermCap : int32_t(q);
}

bool capped(int32_t t) { return t == kTermCap; }

// Q24 -> Q16, round half up (arithmetic shift: floor, as on the host).
int32_t q24_to_q16(int32_t q24) { return (q24 + (int32_t(1) << (kTermBits - kFracBits - 1))) >> (kTermBits - kFracBits); }

// |q| * m added to a running sum; saturates at kHeadroom + 1 so the caller only compares.
uint32_t add_weighted(uint32_t sum, int32_t q, uint8_t m) {
    uint32_t a = uint32_t(abs32(q));
    if (a > kHeadroom) return kHeadroom + 1;
    sum += a * m;
    return sum > kHeadroom ? kHeadroom + 1 : sum;
}

}  // namespace

uint64_t div_round_u64(uint64_t num, uint64_t den) { return (num + den / 2) / den; }

Status check_ps(const PsCoefficients& c) {
    // m + kp (e - e1) + ki e1 with |m| <= 1024, |e - e1| <= 2048
    uint32_t w = add_weighted(add_weighted(0, c.kp, 2), c.ki, 1);
    return w <= kHeadroom ? Status::ok : Status::gain_too_high;
}

Status check_euler(const EulerCoefficients& c) {
    // |P| <= pmax = 1024 (|kp| + 2 |kd|); the ARW keeps I within [lo - pmax, hi + pmax];
    // v = P + I + ki e  ->  1024 + 2 pmax + 1024 |ki|
    uint32_t w = add_weighted(add_weighted(add_weighted(0, c.kp, 2), c.kd, 4), c.ki, 1);
    return w <= kHeadroom ? Status::ok : Status::gain_too_high;
}

Status check_recursive(const RecursiveCoefficients& c) {
    // z^2 + c1 z + c0 with c1 = -a1, c0 = -a2. Jury's conditions for roots in the closed unit disk,
    // |c0| <= 1 and |c1| <= 1 + c0, plus: no repeated root on the circle (c1^2 == 4 c0 with c0 = 1).
    int8_t c1 = int8_t(-c.a1), c0 = int8_t(-c.a2);
    int8_t ac1 = c1 < 0 ? int8_t(-c1) : c1, ac0 = c0 < 0 ? int8_t(-c0) : c0;
    if (ac0 > 1 || ac1 > 1 + c0) return Status::unstable_recursion;
    if (c0 == 1 && ac1 == 2) return Status::unstable_recursion;
    // |u(n-1)|, |u(n-2)| <= 1024 each count once per unit of |a|; the errors once each.
    uint32_t w = uint32_t(ac1 + ac0 - 1) * (kSignalMaxQ16 / kSignalMax);
    if (ac1 + ac0 == 0) w = 0;
    w = add_weighted(add_weighted(add_weighted(w, c.b0, 1), c.b1, 1), c.b2, 1);
    return w <= kHeadroom ? Status::ok : Status::gain_too_high;
}

Status design_ps(const ControllerParams& p, PsCoefficients& out) {
    Status s = check_ranges(p);
    if (s != Status::ok) return s;
    int32_t kp = term_q24(p.kp_milli, 1, 1, kTermBits);
    int32_t ki = p.ti_ms ? term_q24(p.kp_milli, p.ts_ms, p.ti_ms, kTermBits) : 0;
    if (capped(kp) || capped(ki)) return Status::gain_too_high;
    PsCoefficients c = {q24_to_q16(kp), q24_to_q16(ki)};
    s = check_ps(c);
    if (s == Status::ok) out = c;
    return s;
}

Status design_euler(const ControllerParams& p, bool with_derivative, EulerCoefficients& out) {
    Status s = check_ranges(p);
    if (s != Status::ok) return s;
    int32_t kp = term_q24(p.kp_milli, 1, 1, kTermBits);
    int32_t ki = p.ti_ms ? term_q24(p.kp_milli, p.ts_ms, p.ti_ms, kTermBits) : 0;
    int32_t kd = with_derivative ? term_q24(p.kp_milli, p.td_ms, p.ts_ms, kTermBits) : 0;
    if (capped(kp) || capped(ki) || capped(kd)) return Status::gain_too_high;
    EulerCoefficients c = {q24_to_q16(kp), q24_to_q16(ki), q24_to_q16(kd)};
    s = check_euler(c);
    if (s == Status::ok) out = c;
    return s;
}

Status design_bilinear(const ControllerParams& p, bool with_derivative, RecursiveCoefficients& out) {
    Status s = check_ranges(p);
    if (s != Status::ok) return s;
    // Eq. 20: b0 = Kp + Ki', b1 = -Kp + Ki'           with Ki' = Kp Ts / (2 Ti)
    // Eq. 21: b0 = Kp + Ki' + Kd', b1 = 2 Ki' - 2 Kd', b2 = -Kp + Ki' + Kd'   with Kd' = 2 Kp Td / Ts
    int32_t kp = term_q24(p.kp_milli, 1, 1, kTermBits);
    int32_t ki = p.ti_ms ? term_q24(p.kp_milli, p.ts_ms, p.ti_ms, kTermBits - 1) : 0;
    int32_t kd = with_derivative ? term_q24(p.kp_milli, p.td_ms, p.ts_ms, kTermBits + 1) : 0;
    if (capped(kp) || capped(ki) || capped(kd)) return Status::gain_too_high;
    RecursiveCoefficients c;
    c.a1 = with_derivative ? 0 : 1;
    c.a2 = with_derivative ? 1 : 0;
    c.b0 = q24_to_q16(kp + ki + kd);
    c.b1 = with_derivative ? q24_to_q16(2 * (ki - kd)) : q24_to_q16(ki - kp);
    c.b2 = with_derivative ? q24_to_q16(ki + kd - kp) : 0;
    s = check_recursive(c);
    if (s == Status::ok) out = c;
    return s;
}

Status design(Algorithm a, const ControllerParams& p, Coefficients& out) {
    Status s;
    switch (a) {
        case Algorithm::ps: {
            PsCoefficients c;
            s = design_ps(p, c);
            if (s == Status::ok) out = to_unified(c);
            return s;
        }
        case Algorithm::euler_pi:
        case Algorithm::euler_pid: {
            EulerCoefficients c;
            s = design_euler(p, a == Algorithm::euler_pid, c);
            if (s == Status::ok) out = to_unified(c);
            return s;
        }
        default: {
            RecursiveCoefficients c;
            s = design_bilinear(p, a == Algorithm::bilinear_pid, c);
            if (s == Status::ok) out = to_unified(c);
            return s;
        }
    }
}

Status check(Algorithm a, const Coefficients& c) {
    switch (a) {
        case Algorithm::ps: {
            PsCoefficients t;
            from_unified(c, t);
            return (c.k2 || c.a1 || c.a2) ? Status::coefficients_invalid : check_ps(t);
        }
        case Algorithm::euler_pi:
        case Algorithm::euler_pid: {
            EulerCoefficients t;
            from_unified(c, t);
            if (c.a1 || c.a2 || (a == Algorithm::euler_pi && c.k2)) return Status::coefficients_invalid;
            return check_euler(t);
        }
        default: {
            RecursiveCoefficients t;
            from_unified(c, t);
            if (a == Algorithm::bilinear_pi && (c.a2 != 0 || c.k2 != 0)) return Status::unstable_recursion;
            return check_recursive(t);
        }
    }
}

}  // namespace pscontrol
