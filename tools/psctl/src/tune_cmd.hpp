// `psctl tune`: identify the plant from a recorded step (psctl step) and propose parameters:
// Chamraz's inverse-dynamics PS and Bengtsson's Ziegler-Nichols PI/PID, with the sample-time rules.
// `psctl eeprom-image`: a parameter file as an Intel HEX image of the firmware's EEPROM.
#pragma once
#include <CLI/CLI.hpp>

namespace psctl {
void add_tune_commands(CLI::App& app);
}
