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
    Recorder(Device& dev, double tv_s, double eps_, int every_) : d(dev), tv(tv_s * every_), eps(eps_), every(every_) {}
    Device& d;
    double tv, eps;  // tv: the time between two data lines (T_v * every)
    long every;
    long n0 = -1, last_n = -1;
    long missing = 0;  // data lines that never arrived (n jumped): a lossy line, another reader
    double prev_m = -1;
    std::vector<CaptureRow> rows;
    bool recording = true;
    void take(const DataLine& l) {
        if (!recording) return;
        if (n0 < 0) n0 = l.n;
        if (last_n >= 0 && l.n - last_n > every) missing += (l.n - last_n) / every - 1;
        last_n = l.n;
        const double u = eps > 0 && prev_m >= 0 ? prev_m : l.m_V;
        prev_m = l.m_V;
        rows.push_back({double(l.n - n0) * (tv / every), l, u});
    }
    void restart() {  // a new capture from the next line on (the lines before were settling)
        rows.clear();
        n0 = -1;
        missing = 0;
    }
    double t() const { return rows.empty() ? 0 : rows.back().t_s; }
    // Collects until the capture spans `until` seconds, or Ctrl-C (returns; g_interrupted tells). No new
    // data line for `timeout` seconds is an error, whatever else arrives meanwhile.
    void until(double t_end, double timeout, const char* what, double progress_total) {
        auto last = std::chrono::steady_clock::now();
        size_t seen = rows.size();
        const bool tty = isatty(2);
        double next_report = t() + 10;
        try {
            while (t() < t_end && !g_interrupted) {
                d.pump(0.25);
                if (rows.size() == seen) {
                    if (std::chrono::steady_clock::now() - last > std::chrono::duration<double>(timeout))
                        throw LinkError(d.port() + ": no data lines for " + std::to_string(int(timeout)) + " s");
                    continue;
                }
                seen = rows.size();
                last = std::chrono::steady_clock::now();
                // progress: in place on a terminal; a line every 10 s of capture otherwise (logs, CI)
                if (tty && rows.size() % 10 == 0) {
                    std::fprintf(stderr, "\r%s: %6.1f of %.1f s, %zu lines", what, t(), progress_total, rows.size());
                } else if (!tty && progress_total >= 20 && t() >= next_report) {
                    std::fprintf(stderr, "%s: %.0f of %.0f s, %zu lines\n", what, t(), progress_total, rows.size());
                    next_report += 10;
                }
            }
        } catch (const Interrupted&) {
            // the caller restores the board and writes what was captured
        }
        if (tty) std::fprintf(stderr, "\n");
    }
};

// Sends each command even if one before it failed (a board that did not answer `log off` in time must
// still get its mode back), each once more if its reply did not come (a command lost on the line; all
// of them can be repeated); the first failure is returned, empty if all went through.
std::string run_all(Device& d, const std::vector<std::string>& commands) {
    d.restoring();
    std::string first_error;
    for (const auto& c : commands) {
        for (int attempt = 1;; ++attempt) {
            try {
                d.command(c);
                break;
            } catch (const LinkError& e) {
                if (attempt < 2) continue;
                if (first_error.empty()) first_error = e.what();
            } catch (const std::exception& e) {
                if (first_error.empty()) first_error = e.what();
            }
            break;
        }
    }
    return first_error;
}

// The capture's result: lines lost on the way make it unusable for identification (exit status 3).
void report_missing(const Recorder& rec, const std::string& csv) {
    if (!rec.missing) return;
    std::cerr << "psctl: " << csv << ": " << rec.missing << " of " << rec.missing + long(rec.rows.size())
              << " samples missing (the sample index n jumps: a lossy line, or another program reading the port)\n";
    g_exit_status = 3;
}

}  // namespace

void log_cmd(const GlobalOptions& g, double duration, const std::string& csv, const std::string& plot, int every) {
    auto d = connect(g);
    Recorder rec(*d, number_param(*d, "tv"), number_param(*d, "eps"), every);
    d->on_data([&rec](const DataLine& l) { rec.take(l); });
    try {
        d->command(every == 1 ? "log on" : "log every " + std::to_string(every));
        rec.until(duration, std::max(3.0, 3 * rec.tv), "log", duration);
    } catch (const Interrupted&) {
        // Ctrl-C inside `log on`: the board may have started logging; stopped and written below
    } catch (...) {
        run_all(*d, {"log off"});
        throw;
    }
    rec.recording = false;
    const std::string off_failed = run_all(*d, {"log off"});
    write_capture_csv(csv, rec.rows);  // also after Ctrl-C: the capture so far
    std::cout << "logged " << rec.rows.size() << " lines, " << rec.t() << " s, into " << csv << "\n";
    if (!off_failed.empty()) throw LinkError(off_failed + " (the board may still be logging)");
    report_missing(rec, csv);
    if (!plot.empty()) write_capture_plot(plot, csv, "psctl log " + g.port);
}

void step_cmd(const GlobalOptions& g, const StepOptions& o) {
    auto d = connect(g);
    const double tv = number_param(*d, "tv"), eps = number_param(*d, "eps");
    const std::string old_mode = text_param(*d, "mode"), old_m = text_param(*d, "m");
    Recorder rec(*d, tv, eps, 1);
    rec.recording = false;
    d->on_data([&rec](const DataLine& l) { rec.take(l); });
    // whatever happens from here (an error, Ctrl-C, SIGTERM), the board ends in the mode it had, with the
    // manual output it had: in auto, m is what a later switch to manual would not use (it copies the
    // output), but it is a parameter that `get` shows and `save` stores, so it is put back too
    const std::vector<std::string> restore =
        old_mode == "auto" ? std::vector<std::string>{"log off", "mode auto", "set m " + old_m}
                           : std::vector<std::string>{"log off", "set m " + old_m};
    try {
        d->command("mode manual");
        char v[32];
        std::snprintf(v, sizeof v, "%.3f", o.from);
        d->command(std::string("set m ") + v);
        d->command("log on");
        rec.recording = true;  // settling at U0: recorded, then dropped
        rec.until(o.settle, 3 + 3 * tv, "settle", o.settle);
        rec.restart();
        const double pre = o.pre >= 0 ? o.pre : std::max(5 * tv, 0.1 * o.duration);
        rec.until(pre, 3 + 3 * tv, "before the step", pre);
        std::snprintf(v, sizeof v, "%.3f", o.to);
        if (!g_interrupted) d->command(std::string("set m ") + v);
        const double t_step = rec.t();
        rec.until(t_step + o.duration, 3 + 3 * tv, "step", t_step + o.duration);
        rec.recording = false;
    } catch (const Interrupted&) {
        // Ctrl-C inside a command (set m): restored and written below, like one between the commands
    } catch (...) {
        run_all(*d, restore);
        throw;
    }
    rec.recording = false;
    const std::string restore_failed = run_all(*d, restore);
    write_capture_csv(o.csv, rec.rows);
    if (!restore_failed.empty())
        throw LinkError(restore_failed + " (the capture so far is in " + o.csv + "; the board may not be back in " +
                        old_mode + " mode)");
    std::cout << "step " << o.from << " V -> " << o.to << " V: " << rec.rows.size() << " lines, " << rec.t()
              << " s, into " << o.csv << " (mode " << old_mode << " restored)\n";
    report_missing(rec, o.csv);
    if (!o.plot.empty()) write_capture_plot(o.plot, o.csv, "psctl step " + g.port);
}

}  // namespace psctl
