// The figures of one 17-minute heating test (docs/heating.md defines each), computed from a pssim trace:
// overshoot, rise time, time to stay within +-0.5 C, the steady oscillation over the last 5 minutes,
// IAE and the output's travel. Temperatures in C, times in s from the test's event.
#pragma once
#include <cmath>
#include <string>
#include <vector>

namespace psstudy {

struct TraceSample {
    double t_s;   // simulated time
    double y_C;   // the plant's temperature (the sensor's true value, not the ADC code)
    double m_V;   // the controller's output as its data lines report it (NaN before the first)
};

enum class TestKind { step_up, step_down, cooling };

struct TestWindow {
    TestKind kind;
    double event_s;   // the set value step or the perturbation
    double length_s;  // 17 minutes
    double from_C;    // the set value before (the temperature before the perturbation)
    double to_C;      // the set value after (the same as from_C for the cooling test)
    double dip_C;     // cooling: the size of the perturbation (positive), else 0
};

struct TestFigures {
    double overshoot_C = 0;  // beyond the set value, on the far side of the step (cooling: after the dip)
    double rise_s = -1;      // steps: 10 % -> 90 % of the step; cooling: until 90 % of the dip is back
    double settle_s = -1;    // from the event until |y - w| <= 0.5 C for good; -1: never in the window
    double osc_C = 0;        // (max - min) / 2 of y over the window's last 5 minutes
    double osc_before_C = 0; // the same over the 5 minutes before them (growing or dying out?)
    double mean_tail_C = 0;  // the mean of y over the last 5 minutes
    double m_tail_lo_V = NAN, m_tail_hi_V = NAN;  // the output's range over the last 5 minutes
    double iae_Cs = 0;       // integral of |w - y| over the window
    double travel_pct = 0;   // sum of |changes| of the output, in % duty (5 V = 100 %)
};

constexpr double kBandC = 0.5;       // the settling band
constexpr double kTailS = 300.0;     // the last 5 minutes
TestFigures test_figures(const std::vector<TraceSample>& trace, const TestWindow& w);

// Reads t_s, y_C and m_V from a pssim CSV (the heater's columns); throws std::runtime_error naming the file.
std::vector<TraceSample> read_heater_csv(const std::string& path);

}  // namespace psstudy
