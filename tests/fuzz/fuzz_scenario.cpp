// pssim's scenario parser (parse_scenario_text: --scenario FILE) on arbitrary text.
// Checks beyond "no crash": only InputError is thrown; an accepted scenario's events are sorted, at finite
// times >= 0, and each holds what its kind allows (ADC channel 0..7 and 0..5.5 V, button 0..3, a
// positive finite load, a perturbation in C or V, a non-empty one-line uart text); end_time() is finite.
#include <cmath>

#include "fuzz_check.hpp"
#include "pssim/scenario.hpp"
#include "pssim/simulator.hpp"

using pssim::Event;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    pssim::Scenario sc;
    try {
        sc = pssim::parse_scenario_text(fuzz_text(data, size), "f");
    } catch (const pssim::InputError&) {
        return 0;
    }
    double last = 0;
    for (const Event& e : sc.events) {
        FUZZ_CHECK(std::isfinite(e.t) && e.t >= 0 && e.t >= last, "%s: time %g after %g", e.where.c_str(), e.t, last);
        last = e.t;
        switch (e.kind) {
            case Event::Kind::uart:
                FUZZ_CHECK(!e.text.empty() && e.text.find('\n') == std::string::npos, "%s: uart text", e.where.c_str());
                break;
            case Event::Kind::load_on:
                FUZZ_CHECK(std::isfinite(e.value) && e.value > 0, "%s: load %g", e.where.c_str(), e.value);
                break;
            case Event::Kind::adc:
                FUZZ_CHECK(e.channel >= 0 && e.channel <= 7 && e.value >= 0 && e.value <= 5.5, "%s: adc %d %g",
                           e.where.c_str(), e.channel, e.value);
                break;
            case Event::Kind::button_press:
            case Event::Kind::button_release:
                FUZZ_CHECK(e.channel >= 0 && e.channel <= 3, "%s: button %d", e.where.c_str(), e.channel);
                break;
            case Event::Kind::perturb:
                FUZZ_CHECK(std::isfinite(e.value) && (e.text == "C" || e.text == "V"), "%s: perturb %g %s",
                           e.where.c_str(), e.value, e.text.c_str());
                break;
            default: break;
        }
    }
    FUZZ_CHECK(std::isfinite(sc.end_time()), "end_time %g", sc.end_time());
    return 0;
}
