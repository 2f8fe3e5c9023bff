// Scenarios: timed events for a simulated run, from a small text file or a built-in preset.
//
//   # comment                        one event per line: <time in s> <command> [arguments]
//   0.05 uart set kr 1               send a line to the firmware (the rest of the line, plus "\n")
//   3.0  load on 20000               connect the load resistor across C (ohms; default 20 kOhm)
//   6.0  load off
//   1.0  adc 4 2.5                   set an analog input (channel 0..7) to a voltage
//   2.0  button 0 press              press / release a MiniMEXLE button (0..3, PC0..PC3, active low)
//   2.0  press S2 0.15               press S2 (S1..S4 = buttons 0..3), release it 0.15 s later
//                                    (the duration is optional, 0.1 s by default)
//   2.0  hold S3 1.2                 the same, the duration required (a held button, e.g. to repeat)
//   20   perturb -5C                 a sudden step of the plant's output state (Bengtsson's cold spray on
//   20   perturb -0.5V               the heater): y jumps by the amount at once, then the plant recovers
//                                    by itself (its own T); C needs a plant whose output is a temperature
//                                    (--plant heater), V is volts of the plant's output
//   4.0  power-cycle                 power off and on (EEPROM kept, saved to --eeprom)
//   4.5  reset                       external reset (the reset button)
//   9.5  end                         stop the run
//
// "uart set w <V>" lines are also the setpoint steps the metrics are computed for.
#pragma once
#include <string>
#include <vector>

namespace pssim {

struct Event {
    enum class Kind { uart, load_on, load_off, adc, button_press, button_release, perturb, power_cycle, reset, end };
    double t = 0;
    Kind kind = Kind::end;
    std::string text;   // uart: the line; perturb: the unit, "C" or "V"
    double value = 0;   // load ohms, adc volts, perturb amount (in its unit)
    int channel = 0;    // adc channel, button number
    std::string where;  // file:line, for messages
};

struct Scenario {
    std::string name;
    std::vector<Event> events;  // sorted by time (stable)
    double end_time() const;    // the first `end`, or the last event time + 1 s
};

// Parses a scenario file; throws InputError("FILE:LINE: reason").
Scenario parse_scenario_file(const std::string& path);
Scenario parse_scenario_text(const std::string& text, const std::string& origin);
// fig12, fig13; throws InputError for an unknown name.
Scenario preset_scenario(const std::string& name);
std::vector<std::string> preset_names();
bool is_preset(const std::string& name);

}  // namespace pssim
