// Option checks with messages that name sensible limits (CLI11's PositiveNumber prints the largest
// double, 309 digits, as the maximum): "--duration: -1 is not a positive number".
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace psctl {

CLI::Validator positive();                        // > 0
CLI::Validator non_negative();                    // >= 0
CLI::Validator between(double lo, double hi);     // lo .. hi, both included

}  // namespace psctl
