// `psctl log` and `psctl step`: data lines captured into CSV rows (capture.cpp writes them).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "board_cmd.hpp"
#include "capture.hpp"

namespace psctl {
namespace {

struct Recorder {
    Recorder(Device& dev, double tv_s, double eps_) : d(dev), tv(tv_s), eps(eps_) {}
    Device& d;
    double tv, eps;
    long n0 = -1;
    double prev_m = -1;
    std::vector<CaptureRow> rows;
    bool recording = true;
    void take(const DataLine& l) {
        if (!recording) return;
        if (n0 < 0) n0 = l.n;
        const double u = eps > 0 && prev_m >= 0 ? prev_m : l.m_V;
        prev_m = l.m_V;
        rows.push_back({double(l.n - n0) * tv, l, u});
    }
    double t() const { return rows.empty() ? 0 : rows.back().t_s; }
    // Collects until the capture spans `until` seconds; a silence of `timeout` is an error.
    void until(double t_end, double timeout, const char* what, double progress_total) {
        auto last = std::chrono::steady_clock::now();
        const bool tty = isatty(2);
        double next_report = t() + 10;
        while (t() < t_end && !g_interrupted) {
            if (!d.pump(0.25)) {
                if (std::chrono::steady_clock::now() - last > std::chrono::duration<double>(timeout))
                    throw LinkError(d.port() + ": no data lines for " + std::to_string(int(timeout)) + " s");
                continue;
            }
            last = std::chrono::steady_clock::now();
            // progress: in place on a terminal; a line every 10 s of capture otherwise (logs, CI)
            if (tty && rows.size() % 10 == 0) {
                std::fprintf(stderr, "\r%s: %6.1f of %.1f s, %zu lines", what, t(), progress_total, rows.size());
            } else if (!tty && progress_total >= 20 && t() >= next_report) {
                std::fprintf(stderr, "%s: %.0f of %.0f s, %zu lines\n", what, t(), progress_total, rows.size());
                next_report += 10;
            }
        }
        if (tty) std::fprintf(stderr, "\n");
    }
};

}  // namespace

void log_cmd(const GlobalOptions& g, double duration, const std::string& csv, const std::string& plot, int every) {
    auto d = connect(g);
    Recorder rec(*d, number_param(*d, "tv") * every, number_param(*d, "eps"));
    d->on_data([&rec](const DataLine& l) { rec.take(l); });
    d->command(every == 1 ? "log on" : "log every " + std::to_string(every));
    try {
        rec.until(duration, std::max(3.0, 3 * rec.tv), "log", duration);
    } catch (...) {
        d->command("log off");
        throw;
    }
    rec.recording = false;
    d->command("log off");
    write_capture_csv(csv, rec.rows);
    std::cout << "logged " << rec.rows.size() << " lines, " << rec.t() << " s, into " << csv << "\n";
    if (!plot.empty()) write_capture_plot(plot, csv, "psctl log " + g.port);
    if (g_interrupted) g_exit_status = 130;
}

void step_cmd(const GlobalOptions& g, const StepOptions& o) {
    auto d = connect(g);
    const double tv = number_param(*d, "tv"), eps = number_param(*d, "eps");
    const std::string old_mode = text_param(*d, "mode"), old_m = text_param(*d, "m");
    Recorder rec(*d, tv, eps);
    rec.recording = false;
    d->on_data([&rec](const DataLine& l) { rec.take(l); });
    // whatever happens from here (an error, Ctrl-C), the board ends in the mode it had
    auto restore = [&] {
        d->command("log off");
        if (old_mode == "auto") d->command("mode auto");
        else d->command("set m " + old_m);
    };
    try {
        d->command("mode manual");
        char v[32];
        std::snprintf(v, sizeof v, "%.3f", o.from);
        d->command(std::string("set m ") + v);
        d->command("log on");
        rec.recording = true;  // settling at U0: recorded, then dropped
        rec.until(o.settle, 3 + 3 * tv, "settle", o.settle);
        rec.rows.clear();
        rec.n0 = -1;
        const double pre = o.pre >= 0 ? o.pre : std::max(5 * tv, 0.1 * o.duration);
        rec.until(pre, 3 + 3 * tv, "before the step", pre);
        std::snprintf(v, sizeof v, "%.3f", o.to);
        if (!g_interrupted) d->command(std::string("set m ") + v);
        const double t_step = rec.t();
        rec.until(t_step + o.duration, 3 + 3 * tv, "step", t_step + o.duration);
        rec.recording = false;
    } catch (...) {
        restore();
        throw;
    }
    restore();
    write_capture_csv(o.csv, rec.rows);
    std::cout << "step " << o.from << " V -> " << o.to << " V: " << rec.rows.size() << " lines, " << rec.t()
              << " s, into " << o.csv << " (mode " << old_mode << " restored)\n";
    if (!o.plot.empty()) write_capture_plot(o.plot, o.csv, "psctl step " + g.port);
    if (g_interrupted) g_exit_status = 130;
}

}  // namespace psctl
