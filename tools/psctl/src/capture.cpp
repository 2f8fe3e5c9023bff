#include "capture.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace psctl {

void write_capture_csv(const std::string& path, const std::vector<CaptureRow>& rows) {
    std::ofstream f(path);
    if (!f) throw std::invalid_argument(path + ": cannot write the CSV file");
    f << "t_s,n,w_V,y_V,m_V,u_V,e_V,mode,sat\n";
    char line[160];
    for (const auto& r : rows) {
        std::snprintf(line, sizeof line, "%.4f,%ld,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%d\n", r.t_s, r.d.n, r.d.w_V, r.d.y_V,
                      r.d.m_V, r.u_V, r.d.e_V, r.d.mode, r.d.sat);
        f << line;
    }
    if (!f) throw std::invalid_argument(path + ": write failed");
}

void write_capture_plot(const std::string& png, const std::string& csv, const std::string& title) {
    const std::string script =
        "set terminal pngcairo size 1000,560 noenhanced font ',10'\n"
        "set output '" + png + "'\n"
        "set datafile separator ','\nset key top right\nset grid\n"
        "set title '" + title + "'\nset xlabel 't [s]'\nset ylabel 'V'\nset yrange [-0.1:5.2]\n"
        "plot '" + csv + "' using 1:6 every ::1 with steps lc rgb '#a0c0ff' title 'u (output)', "
        "'' using 1:3 every ::1 with lines dt 2 lw 2 lc 'black' title 'w (setpoint)', "
        "'' using 1:4 every ::1 with lines lw 2 lc 'red' title 'y (measured)'\n";
    std::FILE* g = popen("gnuplot", "w");
    if (!g) throw std::runtime_error("gnuplot not found (apt-get install gnuplot-nox)");
    std::fputs(script.c_str(), g);
    if (pclose(g) != 0) throw std::runtime_error("gnuplot failed writing " + png);
}

}  // namespace psctl
