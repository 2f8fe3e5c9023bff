// A plant driven by a piecewise-constant input voltage and read at any instant. Time is in seconds and
// never goes backwards; between input changes the plant is integrated exactly (no fixed-step solver).
#pragma once
#include <memory>

namespace psdesign {

class Plant {
public:
    virtual ~Plant() = default;
    // From time t on the input is u (volts). t >= every earlier t given to the plant.
    virtual void set_input(double t, double u) = 0;
    // The output at time t (volts), advancing the state to t.
    virtual double output(double t) = 0;
    // The output at t assuming the present input holds until then, without advancing the state.
    virtual double predict(double t) const = 0;
    // Switchable load (only plants that have one react); ohms ignored when off.
    virtual void set_load(double /*t*/, bool /*on*/, double /*ohms*/) {}
    // A sudden step of the output state at time t (e.g. cold spray on a heated resistor): y jumps by
    // delta_out volts at once and then the plant follows its own dynamics back. false: not supported.
    virtual bool perturb(double /*t*/, double /*delta_out*/) { return false; }
    // Sensor volts per degree Celsius (0 V at 0 C) for a plant whose output is a temperature; 0: not one.
    virtual double volts_per_celsius() const { return 0.0; }
    // A copy with the same state (the harness replays a run from it to produce the trace).
    virtual std::unique_ptr<Plant> clone() const = 0;
};

}  // namespace psdesign
