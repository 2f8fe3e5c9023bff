#include "pscontrol/coefficients.hpp"

#include "pscontrol/fixed_point.hpp"

namespace pscontrol {
namespace {

constexpr int kTermBits = 24;  // terms are formed in Q24, then the sum is rounded once to Q16
constexpr int64_t kInt32MaxL = 2147483647LL;

// kp_milli * num * 2^shift / (1000 * den), rounded to nearest; num, den in ms.
int64_t term_q24(uint16_t kp_milli, uint32_t num, uint32_t den, int shift) {
    uint64_t n = uint64_t(kp_milli) * num;
    n <<= shift;
    return int64_t(div_round_u64(n, uint64_t(1000) * den));
}

// Q24 -> Q16, round half up; fails when the result does not fit int32.
bool q24_to_q16(int64_t q24, int32_t& out) {
    int64_t q16 = (q24 + (int64_t(1) << (kTermBits - kFracBits - 1))) >> (kTermBits - kFracBits);
    if (q16 > kInt32MaxL || q16 < -kInt32MaxL) return false;
    out = int32_t(q16);
    return true;
}

int64_t abs64(int64_t v) { return v < 0 ? -v : v; }

// The largest |error| and |error difference| a law ever multiplies, in counts.
constexpr int64_t kE = kSignalMax;
constexpr int64_t kDeltaE = 2 * kSignalMax;

}  // namespace

uint64_t div_round_u64(uint64_t num, uint64_t den) { return (num + den / 2) / den; }

Status check_ps(const PsCoefficients& c) {
    int64_t worst = int64_t(kSignalMaxQ16) + abs64(c.kp) * kDeltaE + abs64(c.ki) * kE;
    return worst <= kInt32MaxL ? Status::ok : Status::gain_too_high;
}

Status check_euler(const EulerCoefficients& c) {
    // |P| <= pmax; the ARW keeps I within [lo - pmax, hi + pmax]; v = P + I + ki e.
    int64_t pmax = abs64(c.kp) * kE + abs64(c.kd) * kDeltaE;
    int64_t worst = int64_t(kSignalMaxQ16) + 2 * pmax + abs64(c.ki) * kE;
    return worst <= kInt32MaxL ? Status::ok : Status::gain_too_high;
}

Status check_recursive(const RecursiveCoefficients& c) {
    // z^2 + c1 z + c0 with c1 = -a1, c0 = -a2. Jury's conditions for roots in the closed unit disk,
    // |c0| <= 1 and |c1| <= 1 + c0, plus: no repeated root on the circle (c1^2 == 4 c0 with c0 = 1).
    int c1 = -c.a1, c0 = -c.a2;
    int ac1 = c1 < 0 ? -c1 : c1, ac0 = c0 < 0 ? -c0 : c0;
    if (ac0 > 1 || ac1 > 1 + c0) return Status::unstable_recursion;
    if (c0 == 1 && c1 * c1 == 4) return Status::unstable_recursion;
    int64_t worst = int64_t(ac1 + ac0) * kSignalMaxQ16 +
                    (abs64(c.b0) + abs64(c.b1) + abs64(c.b2)) * kE;
    return worst <= kInt32MaxL ? Status::ok : Status::gain_too_high;
}

Status design_ps(const ControllerParams& p, PsCoefficients& out) {
    Status s = check_ranges(p);
    if (s != Status::ok) return s;
    PsCoefficients c;
    int64_t ki = p.ti_ms ? term_q24(p.kp_milli, p.ts_ms, p.ti_ms, kTermBits) : 0;
    if (!q24_to_q16(term_q24(p.kp_milli, 1, 1, kTermBits), c.kp) || !q24_to_q16(ki, c.ki))
        return Status::gain_too_high;
    s = check_ps(c);
    if (s == Status::ok) out = c;
    return s;
}

Status design_euler(const ControllerParams& p, bool with_derivative, EulerCoefficients& out) {
    Status s = check_ranges(p);
    if (s != Status::ok) return s;
    EulerCoefficients c;
    int64_t ki = p.ti_ms ? term_q24(p.kp_milli, p.ts_ms, p.ti_ms, kTermBits) : 0;
    int64_t kd = with_derivative ? term_q24(p.kp_milli, p.td_ms, p.ts_ms, kTermBits) : 0;
    if (!q24_to_q16(term_q24(p.kp_milli, 1, 1, kTermBits), c.kp) || !q24_to_q16(ki, c.ki) ||
        !q24_to_q16(kd, c.kd))
        return Status::gain_too_high;
    s = check_euler(c);
    if (s == Status::ok) out = c;
    return s;
}

Status design_bilinear(const ControllerParams& p, bool with_derivative, RecursiveCoefficients& out) {
    Status s = check_ranges(p);
    if (s != Status::ok) return s;
    // Eq. 20: b0 = Kp + Ki', b1 = -Kp + Ki'           with Ki' = Kp Ts / (2 Ti)
    // Eq. 21: b0 = Kp + Ki' + Kd', b1 = 2 Ki' - 2 Kd', b2 = -Kp + Ki' + Kd'   with Kd' = 2 Kp Td / Ts
    int64_t kp = term_q24(p.kp_milli, 1, 1, kTermBits);
    int64_t ki = p.ti_ms ? term_q24(p.kp_milli, p.ts_ms, p.ti_ms, kTermBits - 1) : 0;
    RecursiveCoefficients c;
    bool fits;
    if (with_derivative) {
        int64_t kd = term_q24(p.kp_milli, p.td_ms, p.ts_ms, kTermBits + 1);
        c.a1 = 0;
        c.a2 = 1;
        fits = q24_to_q16(kp + ki + kd, c.b0) && q24_to_q16(2 * ki - 2 * kd, c.b1) &&
               q24_to_q16(-kp + ki + kd, c.b2);
    } else {
        c.a1 = 1;
        c.a2 = 0;
        c.b2 = 0;
        fits = q24_to_q16(kp + ki, c.b0) && q24_to_q16(-kp + ki, c.b1);
    }
    if (!fits) return Status::gain_too_high;
    s = check_recursive(c);
    if (s == Status::ok) out = c;
    return s;
}

}  // namespace pscontrol
