#include "cli_checks.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace psctl {
namespace {

std::string number_text(double v) {  // 5, 0.5, 10000
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

// The value as a finite number, or the message for a text that is not one.
bool to_number(const std::string& s, double& v, std::string& why) {
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) {
        why = "'" + s + "' is not a number";
        return false;
    }
    return true;
}

CLI::Validator check(std::string desc, std::function<std::string(double, const std::string&)> test) {
    return CLI::Validator(
        [test](std::string& s) {
            double v;
            std::string why;
            if (!to_number(s, v, why)) return why;
            return test(v, s);
        },
        desc);
}

}  // namespace

CLI::Validator positive() {
    return check("POSITIVE", [](double v, const std::string& s) {
        return v > 0 ? std::string() : s + " is not a positive number";
    });
}

CLI::Validator non_negative() {
    return check("NONNEGATIVE", [](double v, const std::string& s) {
        return v >= 0 ? std::string() : s + " is negative (0 or more)";
    });
}

CLI::Validator between(double lo, double hi) {
    const std::string range = number_text(lo) + " .. " + number_text(hi);
    return check("in " + range, [lo, hi, range](double v, const std::string& s) {
        return v >= lo && v <= hi ? std::string() : s + " is out of range (" + range + ")";
    });
}

}  // namespace psctl
