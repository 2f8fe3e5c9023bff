// Data-line captures as CSV (and a gnuplot PNG of them).
#pragma once
#include <string>
#include <vector>

#include "device.hpp"

namespace psctl {

struct CaptureRow {
    double t_s;  // since the first line of the capture: (n - n0) * T_v
    DataLine d;
    double u_V;  // the output in effect at t (T_v * eps after the sample that computed it)
};

void write_capture_csv(const std::string& path, const std::vector<CaptureRow>& rows);
void write_capture_plot(const std::string& png, const std::string& csv, const std::string& title);

}  // namespace psctl
