// `psctl tune`: identify the plant from a recorded step (psctl step) and propose parameters:
// Chamraz's inverse-dynamics PS and Bengtsson's Ziegler-Nichols PI/PID, with the sample-time rules.
#pragma once
#include <CLI/CLI.hpp>

namespace psctl {
void add_tune_command(CLI::App& app);
}
