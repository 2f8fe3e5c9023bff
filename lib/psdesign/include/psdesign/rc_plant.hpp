// The RC of the MiniMEXLE experiment: R from the PWM pin to the capacitor C, optionally a load resistor
// across C (Chamraz section 4: 20 kOhm, which makes K = 2/3 and T = 1/3 s). Exact between changes:
//   y(t + h) = K u + (y(t) - K u) exp(-h / T),  K = R_L / (R + R_L),  T = C (R || R_L)
#pragma once
#include "psdesign/plant.hpp"

namespace psdesign {

class RcPlant : public Plant {
public:
    RcPlant(double r_ohm = 10e3, double c_farad = 50e-6, double y0 = 0.0);
    void set_input(double t, double u) override;
    double output(double t) override;
    double predict(double t) const override;
    std::unique_ptr<Plant> clone() const override { return std::make_unique<RcPlant>(*this); }
    void set_load(double t, bool on, double ohms) override;
    // The capacitor's voltage jumps by delta_out (charge put on or taken off C at once).
    bool perturb(double t, double delta_out) override;

    double gain() const;           // K with the present load
    double time_constant() const;  // T with the present load, s

private:
    double r_, c_, load_ = 0.0;  // load 0 = none
    double t_ = 0.0, y_ = 0.0, u_ = 0.0;
};

}  // namespace psdesign
