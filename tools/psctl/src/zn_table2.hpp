// Bengtsson's Table 2 (the coefficients of his four integer algorithms for a sample time T_s) as
// `psctl design zn` and `psctl tune --ts` print it: one printer, so both show the same lines.
#pragma once
#include <nlohmann/json.hpp>

#include "psdesign/ziegler_nichols.hpp"

namespace psctl {

struct Table2 {
    psdesign::EulerPiCoefficients euler_pi;
    psdesign::EulerPidCoefficients euler_pid;
    psdesign::BilinearPiCoefficients bilinear_pi;
    psdesign::BilinearPidCoefficients bilinear_pid;
};

// From the Table 1 tunings (in the units the coefficients are wanted in) and T_s [s].
Table2 table2(const psdesign::PidTuning& pi, const psdesign::PidTuning& pid, double ts);

// "Integer algorithms (Bengtsson Table 2; rounded, exact in brackets):" and one line per algorithm.
void print_table2(const Table2& t);

// Adds "euler_pi": {"kp", "ki"}, "euler_pid": {...}, "bilinear_pi": {"b0", "b1"}, "bilinear_pid": {...} to j.
void add_table2_json(nlohmann::ordered_json& j, const Table2& t);

}  // namespace psctl
