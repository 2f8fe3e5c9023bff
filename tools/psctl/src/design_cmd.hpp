// `psctl design zn` and `psctl design rc`: offline design calculations, human-readable or --json.
#pragma once
#include <CLI/CLI.hpp>

namespace psctl {
void add_design_commands(CLI::App& app);
}
