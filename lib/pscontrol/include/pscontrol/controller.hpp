// A controller: any of the five laws, with output limits, manual/automatic mode, anti-reset-windup and
// bumpless transfer. One object switches laws at run time (the firmware's `set algo`), and one copy of
// the code serves all of them, which keeps the ATmega88 image small.
//
//   pscontrol::Controller ctl{};                                           // {}: the all-zero default state
//   ctl.configure(pscontrol::Algorithm::ps, pscontrol::kChamrazDefaults);  // K_R 1, T_I 0.5 s, T_v 0.11 s
//   ctl.set_limits(0, 1024);                                               // 0 .. 5 V in counts
//   ctl.set_mode(pscontrol::Mode::automatic);
//   every T_v:  u = ctl.update(w_counts, y_counts);                        // apply u to the PWM
//
// The laws (Q16 state, see fixed_point.hpp and coefficients.hpp), as printed in the papers:
//   ps           m(n) = m(n-1) + kp (e(n) - e(n-1)) + ki e(n-1)           Chamraz eq. 4, velocity form
//   euler_pi/pid u(n) = kp e(n) + I(n) + kd (e(n) - e(n-1)), I += ki e(n)  Bengtsson eq. 8 / 9
//   bilinear_*   u(n) = a1 u(n-1) + a2 u(n-2) + b0 e(n) + b1 e(n-1) + b2 e(n-2)   eq. 20 / 21
// All five run in one kernel, the last form (the PS and Euler laws differenced: coefficients.hpp), so
// one short piece of code with three multiplies serves every law.
//
// Anti-reset-windup, tied to the actuator limits: the stored past outputs are the clamped ones (what the
// actuator did), so the state never leaves [lo, hi] and the law leaves a limit as soon as the error asks
// for it. For the Euler laws this is the positional law whose running sum is re-set every saturated
// sample to I = u_limit - P - D (back-calculation onto the limit); while unsaturated nothing differs.
#pragma once
#include <stdint.h>

#include "pscontrol/coefficients.hpp"
#include "pscontrol/fixed_point.hpp"

namespace pscontrol {

enum class Mode : uint8_t { manual = 0, automatic = 1 };

class Controller {
public:
    // Designs and installs the coefficients of algorithm a; on error nothing changes.
    Status configure(Algorithm a, const ControllerParams& p);
    // The same for parameters already range-checked (check_ranges(p) == ok: design_in_range()).
    Status configure_in_range(Algorithm a, const ControllerParams& p);
    // Installs a ready coefficient set (e.g. from a design tool) after checking it.
    Status set_coefficients(Algorithm a, const Coefficients& c);
    // Output limits in counts, within +-kSignalMax. The present output is clamped into them.
    Status set_limits(int16_t lo, int16_t hi);
    void set_mode(Mode m);
    // The operator's output in manual mode (clamped to the limits); applied from the next update.
    void set_manual_output(int16_t m);
    // Steady state at output u0 (clamped) with zero error history; the mode is kept.
    void reset(int16_t u0);
    // One sample: setpoint and measurement in counts; returns the output in counts.
    int16_t update(int16_t w, int16_t y);

    int16_t output() const { return round_q16_at(u_[0]); }
    int16_t error() const { return e_[1]; }     // the error of the last sample
    // The error is clamped to +-error_limit() counts: kSignalMax unless the gains needed a smaller clamp
    // to stay inside int32 (coefficients.hpp, e_max); 0 until configured (a law with no gains).
    int16_t error_limit() const { return c_.e_max; }
    int8_t saturation() const { return sat_; }  // +1 at the upper limit, -1 at the lower, 0 inside
    Mode mode() const { return mode_; }
    int16_t manual_output() const { return manual_; }
    Algorithm algorithm() const { return alg_; }
    const Coefficients& coefficients() const { return c_; }

private:
    void installed(Algorithm a, bool pid);
    // XOR: one instruction on the high byte (a subtraction takes four); zero stands for kSignalMax.
    int16_t hi() const { return int16_t(hi_x_ ^ kSignalMax); }

    // No member initialisers: the default state is all zero (limits 0 .. kSignalMax, manual mode, output 0,
    // and until configured zero coefficients: a law with no gains, in automatic it outputs the lower
    // limit). A Controller with static storage (the firmware's) then needs no start-up code; a local one
    // must be value-initialised, `Controller c{};` (the typed views below do that themselves).
    Coefficients c_;
    uint8_t terms_;       // products in the kernel: 2, or 3 when b2 != 0 (the PID laws)
    int32_t u_[2];        // the clamped outputs u(n-1) (the present output), u(n-2)
    int16_t e_[3];        // e(n) while a sample runs, e(n-1), e(n-2): the kernel walks them with c_.b0..b2
    int16_t lo_;          // limits in counts; the upper XOR kSignalMax (zero default: kSignalMax)
    int16_t hi_x_;
    int16_t manual_;
    Algorithm alg_;       // ps = 0
    Mode mode_;           // manual = 0
    uint8_t synced_;      // 1: the law runs; 0: track at the next sample (always 0 in manual mode; a byte: no bool made)
    int8_t sat_;
};

// Typed views for code that uses one law only (tests, host tools): the same object with the
// algorithm fixed and the coefficients in the law's own names.
template <Algorithm A, class Typed>
class LawController : public Controller {
public:
    LawController() : Controller() {}  // value-initialised: the all-zero default state
    Status configure(const ControllerParams& p) { return Controller::configure(A, p); }
    Status set_coefficients(const Typed& c) { return Controller::set_coefficients(A, to_unified(c)); }
    Typed coefficients() const {
        Typed t;
        from_unified(Controller::coefficients(), t);
        return t;
    }
};

using PsController = LawController<Algorithm::ps, PsCoefficients>;
using EulerPi = LawController<Algorithm::euler_pi, EulerCoefficients>;
using EulerPid = LawController<Algorithm::euler_pid, EulerCoefficients>;
using BilinearPi = LawController<Algorithm::bilinear_pi, RecursiveCoefficients>;
using BilinearPid = LawController<Algorithm::bilinear_pid, RecursiveCoefficients>;

}  // namespace pscontrol
