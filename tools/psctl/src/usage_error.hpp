// The message for a command line CLI11 refused, saying what was wrong: CLI11's own texts are kept
// except for a missing command, where it says "A subcommand is required" even when the command was
// given but misspelt ("unknown command 'xyz'" instead).
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace psctl {

std::string usage_error_text(const CLI::App& app, const CLI::ParseError& e);

}  // namespace psctl
