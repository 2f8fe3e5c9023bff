// psstudy heating: Bengtsson's heating-plant experiment on the firmware in pssim (docs/heating.md).
// Every run is one pssim process on the real application image; runs go in parallel (--jobs), each
// reporting a progress line; the tables and plots are written into --out.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "heating_plan.hpp"
#include "report.hpp"

namespace fs = std::filesystem;
using namespace psstudy;

namespace {

struct Options {
    std::string tune, tune_ps, tune_text, pssim, firmware, out;
    bool reduced = false;
    unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
};

std::string quote(const std::string& s) { return "'" + s + "'"; }

// Runs one pssim; fills the outcome (exit status, refusal, figures).
Outcome run_one(const Options& o, const Identified& id, const Run& r) {
    const fs::path dir = fs::path(o.out) / "runs";
    const std::string base = (dir / r.id).string();
    std::ofstream(base + ".txt") << scenario_text(r);
    std::string cmd = quote(o.pssim) + " --firmware " + quote(o.firmware) + " --plant " + plant_spec(r, id) +
                      " --scenario " + quote(base + ".txt") + " --csv " + quote(base + ".csv") + " --dt 0.5";
    if (r.plant.adc_noise_lsb) cmd += " --adc-noise " + std::to_string(r.plant.adc_noise_lsb) + " --seed 1";
    cmd += " > " + quote(base + ".log") + " 2>&1";
    Outcome out;
    out.run = r;
    const auto t0 = std::chrono::steady_clock::now();
    const int status = std::system(cmd.c_str());
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
    std::ifstream log(base + ".log");
    for (std::string line; std::getline(log, line);) {
        const auto p = line.find("the firmware refused ");
        if (p != std::string::npos && out.refusal.empty()) out.refusal = line.substr(p + 21);
    }
    if (out.exit_status == 0) {
        out.trace = read_heater_csv(base + ".csv");
        out.figures = test_figures(out.trace, r.test.window);
        out.completed = !out.trace.empty() && out.trace.back().t_s >= r.test.window.event_s + r.test.window.length_s - 1;
    }
    return out;
}

std::vector<Outcome> run_all(const Options& o, const Identified& id, const std::vector<Run>& runs) {
    std::vector<Outcome> results(runs.size());
    std::atomic<size_t> next{0}, done{0};
    std::mutex print;
    auto worker = [&] {
        for (size_t i; (i = next++) < runs.size();) {
            results[i] = run_one(o, id, runs[i]);
            const Outcome& r = results[i];
            std::lock_guard<std::mutex> lock(print);
            std::printf("[%3zu/%zu] %-44s %5.1f s  %s\n", ++done, runs.size(), r.run.id.c_str(), r.wall_s,
                        progress_summary(r).c_str());
            std::fflush(stdout);
        }
    };
    std::vector<std::thread> pool;
    for (unsigned j = 0; j < std::max(1u, o.jobs); ++j) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    return results;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"psstudy - Bengtsson's heating-plant study on the pscontrol firmware in pssim (docs/heating.md)"};
    Options o;
    auto* heating = app.add_subcommand("heating", "the four integer laws, the PS and a KT4 baseline on the heater")->required();
    heating->add_option("--tune", o.tune, "psctl tune --model fopdt --ts 4.4 --json of the identification")->required();
    heating->add_option("--tune-ps", o.tune_ps, "psctl tune ... --tw TW --json: the PS proposal")->required();
    heating->add_option("--tune-text", o.tune_text, "psctl tune's text output, quoted in the results");
    heating->add_option("--pssim", o.pssim, "the pssim binary")->required();
    heating->add_option("--firmware", o.firmware, "the application image")->required()->check(CLI::ExistingFile);
    heating->add_option("--out", o.out, "output directory (runs/, tables, plots)")->required();
    heating->add_flag("--reduced", o.reduced, "CTest's version: the nominal plant only, no stability runs; checks "
                                              "that every run completes and settles and that a repeated run is identical");
    heating->add_option("--jobs", o.jobs, "pssim processes at once")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    try {
        const Identified id = read_tune_json(o.tune, o.tune_ps);
        fs::create_directories(fs::path(o.out) / "runs");
        std::vector<Run> runs = comparison_runs(id, o.reduced);
        const size_t n_comparison = runs.size();
        if (!o.reduced)
            for (const Run& r : stability_runs(id)) runs.push_back(r);
        std::printf("psstudy heating: %zu runs of %.0f simulated s, %u at a time\n", runs.size(),
                    kEventS + kLengthS, o.jobs);
        const auto t0 = std::chrono::steady_clock::now();
        const std::vector<Outcome> results = run_all(o, id, runs);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::vector<Outcome> comparison(results.begin(), results.begin() + long(n_comparison));
        const std::vector<Outcome> stability(results.begin() + long(n_comparison), results.end());

        int failures = 0;
        for (const Outcome& r : comparison) {
            if (!r.completed) {
                std::fprintf(stderr, "psstudy: %s did not complete (pssim exit %d%s%s); see %s/runs/%s.log\n",
                             r.run.id.c_str(), r.exit_status, r.refusal.empty() ? "" : ", refused ",
                             r.refusal.c_str(), o.out.c_str(), r.run.id.c_str());
                ++failures;
            }
        }
        if (o.reduced) {
            // determinism: the first run again, byte for byte
            Run again = runs.front();
            again.id += "-again";
            const Outcome r = run_one(o, id, again);
            const std::string a = slurp((fs::path(o.out) / "runs" / (runs.front().id + ".csv")).string());
            const std::string b = slurp((fs::path(o.out) / "runs" / (again.id + ".csv")).string());
            if (!r.completed || a != b || a.empty()) {
                std::fprintf(stderr, "psstudy: %s is not deterministic: the repeated run's trace differs\n",
                             runs.front().id.c_str());
                ++failures;
            } else {
                std::printf("determinism: %s repeated, traces identical (%zu bytes)\n", runs.front().id.c_str(), a.size());
            }
            for (const Outcome& c : comparison) {
                if (c.completed && !settled(c)) {
                    std::fprintf(stderr, "psstudy: %s did not settle: %s\n", c.run.id.c_str(), progress_summary(c).c_str());
                    ++failures;
                }
            }
        }
        const std::string tune_text = o.tune_text.empty() ? "" : slurp(o.tune_text);
        write_report(o.out, id, tune_text, comparison, stability, wall);
        write_plots(o.out, comparison);
        std::printf("psstudy heating: %zu runs in %.0f s wall; tables in %s/heating-results.md, plots %s/heating-*.png\n",
                    results.size(), wall, o.out.c_str(), o.out.c_str());
        if (failures) {
            std::fprintf(stderr, "psstudy: %d run(s) failed (above)\n", failures);
            return 1;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "psstudy: %s\n", e.what());
        return 2;
    }
    return 0;
}
