// What pssim's scenario parser says of a text: the InputError's message, or "no error".
#pragma once
#include <string>

#include "pssim/simulator.hpp"  // InputError
#include "pssim/scenario.hpp"

inline std::string scenario_error(const std::string& text, const std::string& file = "s.txt") {
    try {
        pssim::parse_scenario_text(text, file);
    } catch (const pssim::InputError& e) {
        return e.what();
    }
    return "no error";
}
