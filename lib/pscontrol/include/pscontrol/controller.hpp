// A controller: one control law plus output limits, manual/automatic mode and bumpless transfer.
//
//   pscontrol::PsController pid;
//   pid.configure(pscontrol::kChamrazDefaults);   // K_R = 1, T_I = 0.5 s, T_v = 0.11 s
//   pid.set_limits(0, 1024);                      // 0 .. 5 V in counts
//   pid.set_mode(pscontrol::Mode::automatic);
//   every T_v:  u = pid.update(w_counts, y_counts);   // apply u to the PWM
//
// Bumpless transfer. In manual mode the law tracks the manual output and the error every sample. The
// first automatic sample after a switch (or after a parameter or limit change) outputs the previous
// output unchanged and re-tracks; the law acts from the next sample on, so no K_P * e step appears.
// Switching to manual keeps the last automatic output as the manual output.
#pragma once
#include <stdint.h>

#include "pscontrol/fixed_point.hpp"
#include "pscontrol/laws.hpp"

namespace pscontrol {

enum class Mode : uint8_t { manual = 0, automatic = 1 };

template <class Law>
class Controller {
public:
    using Coefficients = typename Law::Coefficients;

    // Designs and installs the coefficients; on error nothing changes.
    Status configure(const ControllerParams& p) {
        Coefficients c;
        Status s = Law::design(p, c);
        if (s == Status::ok) install(c);
        return s;
    }
    // Installs a ready coefficient set (e.g. the integers of Bengtsson's Table 2) after checking it.
    Status set_coefficients(const Coefficients& c) {
        Status s = Law::check(c);
        if (s == Status::ok) install(c);
        return s;
    }
    // Output limits in counts, within +-kSignalMax. The present output is clamped into them.
    Status set_limits(int16_t lo, int16_t hi) {
        if (lo > hi || lo < -kSignalMax || hi > kSignalMax) return Status::limits_invalid;
        lo_ = to_q16(lo);
        hi_ = to_q16(hi);
        out_ = clamp32(out_, lo_, hi_);
        manual_ = clamp16(manual_, lo, hi);
        transfer_ = true;
        return Status::ok;
    }
    void set_mode(Mode m) {
        if (m == mode_) return;
        if (m == Mode::manual) manual_ = round_q16(out_);
        transfer_ = true;
        mode_ = m;
    }
    // The operator's output in manual mode (clamped to the limits); applied from the next update.
    void set_manual_output(int16_t m) { manual_ = clamp16(m, round_q16(lo_), round_q16(hi_)); }
    // Steady state at output u0 (clamped) with zero error history; the mode is kept.
    void reset(int16_t u0) {
        out_ = clamp32(to_q16(clamp16(u0, -kSignalMax, kSignalMax)), lo_, hi_);
        manual_ = round_q16(out_);
        law_.reset(out_);
        transfer_ = false;
        sat_ = 0;
    }

    // One sample: setpoint and measurement in counts; returns the output in counts.
    int16_t update(int16_t w, int16_t y) {
        int16_t e = control_error(w, y);
        if (mode_ == Mode::manual) {
            out_ = to_q16(manual_);
            law_.track(c_, out_, e);
            sat_ = 0;
        } else if (transfer_) {
            law_.track(c_, out_, e);
            transfer_ = false;
        } else {
            out_ = law_.step(c_, e, lo_, hi_, sat_);
        }
        e_ = e;
        return round_q16(out_);
    }

    int16_t output() const { return round_q16(out_); }
    int32_t output_q16() const { return out_; }
    int16_t error() const { return e_; }
    int8_t saturation() const { return sat_; }  // +1 at the upper limit, -1 at the lower, 0 inside
    Mode mode() const { return mode_; }
    int16_t manual_output() const { return manual_; }
    const Coefficients& coefficients() const { return c_; }

private:
    void install(const Coefficients& c) {
        c_ = c;
        transfer_ = true;  // re-track at the next sample: a parameter change is bumpless as well
    }

    Law law_;
    Coefficients c_{};
    int32_t lo_ = 0;
    int32_t hi_ = kSignalMaxQ16;
    int32_t out_ = 0;
    int16_t manual_ = 0;
    int16_t e_ = 0;
    Mode mode_ = Mode::manual;
    bool transfer_ = true;
    int8_t sat_ = 0;
};

using PsController = Controller<PsLaw>;
using EulerPi = Controller<EulerLaw<false>>;
using EulerPid = Controller<EulerLaw<true>>;
using BilinearPi = Controller<RecursiveLaw<false>>;
using BilinearPid = Controller<RecursiveLaw<true>>;

extern template class Controller<PsLaw>;
extern template class Controller<EulerLaw<false>>;
extern template class Controller<EulerLaw<true>>;
extern template class Controller<RecursiveLaw<false>>;
extern template class Controller<RecursiveLaw<true>>;

}  // namespace pscontrol
