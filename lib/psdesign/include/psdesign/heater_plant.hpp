// Bengtsson's heating plant (Bengtsson 2020, sections 2.2 and 3.1) as the MiniMEXLE's pin and ADC see it:
// a power resistor heated through a relay, its temperature measured by an LM35.
//
//   sensor: LM35 10 mV/C, amplified x10 -> 0.1 V/C, 0 V at 0 C          y_V = theta_C / 10
//   input:  the mean OC1A voltage u, 0..5 V = 0..100 % heater duty (the share of the supply's power)
//   model:  theta = amb + K_C u(t - L), through 1 / (T s + 1)
//
// The paper's relay PWM has a 4.4 s period; the firmware's PWM is fast (8 MHz / 8 / 1024 = 977 Hz), so
// the plant sees the mean of the pin, which is what the relay's duty is to the resistor (T = 100 s is far
// longer than either period).
#pragma once
#include <memory>

#include "psdesign/linear_plant.hpp"

namespace psdesign {

struct HeaterModel {
    static constexpr double kSensorVoltsPerCelsius = 0.010 * 10.0;  // LM35 10 mV/C, x10 amplifier
    static constexpr double kPinVolts = 5.0;                         // 100 % duty on the pin
    // Fig. 8: duty 20 % -> 60 % moved the sensor from 3.03 V to 3.95 V.
    static constexpr double kStepFromDuty = 0.2, kStepToDuty = 0.6;
    static constexpr double kStepFromSensorV = 3.03, kStepToSensorV = 3.95;
    // K = 0.92 V / (0.4 x 5 V) = 0.46 sensor volt per pin volt (4.6 C per pin volt)
    static constexpr double kPaperK = (kStepToSensorV - kStepFromSensorV) / ((kStepToDuty - kStepFromDuty) * kPinVolts);
    // ambient: 3.03 V at 20 % duty (1 V on the pin) less K x 1 V = 2.57 V = 25.7 C
    static constexpr double kPaperAmbientC =
        (kStepFromSensorV - kPaperK * kStepFromDuty * kPinVolts) / kSensorVoltsPerCelsius;
    static constexpr double kPaperL = 9.0, kPaperT = 100.0;  // s, read from Fig. 8
    // What the sensor can show: 0..5 V on the ADC is 0..50 C (section 2.2).
    static constexpr double kSensorMaxC = kPinVolts / kSensorVoltsPerCelsius;

    double K = kPaperK;           // sensor V per pin V
    double L = kPaperL;           // dead time, s
    double T = kPaperT;           // time constant, s
    double ambient_C = kPaperAmbientC;
    double start_C = kPaperAmbientC;  // at rest at this temperature at t = 0

    static double volts(double celsius) { return celsius * kSensorVoltsPerCelsius; }
    static double celsius(double sensor_volts) { return sensor_volts / kSensorVoltsPerCelsius; }
    double celsius_per_pin_volt() const { return K / kSensorVoltsPerCelsius; }
    // The mean pin voltage that holds `celsius` in steady state: (celsius - amb) / (10 K).
    double u_ss(double celsius) const { return (celsius - ambient_C) / celsius_per_pin_volt(); }
    // The steady temperatures 0..5 V on the pin can hold.
    double lowest_C() const { return ambient_C; }
    double highest_C() const { return ambient_C + celsius_per_pin_volt() * kPinVolts; }
    // Within them (to rounding: the paper's ambient is 25.699999... in binary, and 25.7 must be accepted).
    bool can_hold(double celsius) const { return celsius >= lowest_C() - 1e-9 && celsius <= highest_C() + 1e-9; }
};

// y = amb / 10 + K e^{-L s} / (T s + 1) u, at rest at start_C with u_ss(start_C) on the pin and in the
// dead-time line. Throws std::invalid_argument for K <= 0, L < 0, T <= 0 or a start 0..5 V cannot hold.
class HeaterPlant : public Plant {
public:
    explicit HeaterPlant(const HeaterModel& m = HeaterModel{});

    void set_input(double t, double u) override { lag_.set_input(t, u); }
    double output(double t) override { return ambient_V_ + lag_.output(t); }
    double predict(double t) const override { return ambient_V_ + lag_.predict(t); }
    bool perturb(double t, double delta_out) override { return lag_.perturb(t, delta_out); }
    double volts_per_celsius() const override { return HeaterModel::kSensorVoltsPerCelsius; }
    std::unique_ptr<Plant> clone() const override { return std::make_unique<HeaterPlant>(*this); }

    const HeaterModel& model() const { return model_; }

private:
    HeaterModel model_;
    double ambient_V_;
    LinearPlant lag_;  // the rise above ambient
};

}  // namespace psdesign
