// The plant models pssim offers on its command line: rc | first:K,T | fopdt:K,L,T | second:K,wn,zeta |
// heater[:K=..,L=..,T=..,amb=..,start=..] (Bengtsson's heating plant, psdesign/heater_plant.hpp).
#pragma once
#include <memory>
#include <string>

#include "psdesign/plant.hpp"

namespace pssim {

// Builds the plant of a --plant spec. Every number must be finite; K > 0 (the pin drives 0..5 V and
// the ADC reads 0..5 V: a negative gain gives voltages the ADC cannot see), T > 0, L >= 0, wn > 0,
// zeta >= 0; heater: K > 0, L >= 0, T > 0, amb 0..50 C, start within what 0..5 V on the pin holds (default
// amb), every key once. Throws InputError naming --plant, the model and the parameter as the user wrote them.
std::unique_ptr<psdesign::Plant> make_plant(const std::string& spec);

}  // namespace pssim
