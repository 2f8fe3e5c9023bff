// Running a scenario on the simulated board, and what comes out of it: the metrics per setpoint step
// and per load event or perturbation (docs/simulation.md defines each column), the CSV trace and the
// gnuplot PNG.
#pragma once
#include <string>
#include <vector>

#include "psdesign/step_metrics.hpp"
#include "pssim/board.hpp"
#include "pssim/scenario.hpp"

namespace pssim {

struct StepResult {
    double t_s, from_V, to_V;
    psdesign::StepMetrics m;  // overshoot_pct, rise_s, settling_2pct_s, settling_1pct_s, ss_error, ripple
};

struct LoadResult {
    double t_s;
    bool on;
    double ohms;
    double max_deviation_mV;  // largest |y - w| after the event, until the next event
    double band_mV;           // 1 % of the last setpoint step (30 mV for the 3 V steps), 30 mV if none
    double recovery_s;        // from the event until |y - w| stays within the band; -1 never
};

// A `perturb` line: the output step, and how the loop got back (the same measures as a load event).
struct PerturbResult {
    double t_s;
    double delta_V;           // the step of the plant's output (a C step converted with the sensor's scale)
    double max_deviation_mV;  // largest |y - w| after the event, until the next event
    double band_mV;           // as for loads
    double recovery_s;        // from the event until |y - w| stays within the band; -1 never
};

// A scenario `uart` line the firmware answered with `err ...` (docs/protocol.md: every reply is one
// line starting with ok or err; replies are matched to the scenario's lines in order).
struct Refusal {
    std::string where;    // FILE:LINE of the scenario line
    double t_s;           // when it was sent
    std::string command;  // the line sent
    std::string reply;    // the firmware's answer, "err ..."
};

struct RunResult {
    std::vector<StepResult> steps;  // the setpoint steps the firmware accepted
    std::vector<Refusal> refused;
    std::vector<LoadResult> loads;
    std::vector<PerturbResult> perturbations;
    double end_s = 0;
    bool avr_stopped = false;     // crashed or `cli; sleep`
    std::string strict_failure;   // set when --strict stopped the run
};

// Runs the events in time order (each applied when the simulation reaches its time) for duration_s
// simulated seconds (events after it are not run, a scenario's `end` does not cut it short), or, if
// duration_s <= 0, until the scenario's end. Setpoint steps are the "uart set w <V>" events the
// firmware accepted (at the value its `ok w=...` reply names); refused lines are listed in `refused`.
// Throws InputError before anything runs if the scenario's perturb lines cannot act on the plant.
RunResult run_scenario(Board& board, const Scenario& sc, double duration_s, double dt_s = 0.001);

// The scenario's perturb lines checked against the plant: a C step needs a plant whose output is a
// temperature (volts_per_celsius() > 0), any step a plant that has one. Throws InputError naming the line.
void check_perturbations(const Scenario& sc, const psdesign::Plant& plant);
// A perturb event's step in volts of the plant's output.
double perturb_volts(const Event& e, const psdesign::Plant& plant);

void compute_metrics(const Scenario& sc, const std::vector<TraceRow>& trace, RunResult& r);

// volts_per_celsius > 0 (a temperature plant, psdesign::Plant::volts_per_celsius) adds y_C,w_C after the
// other columns (w_C empty where w_V is).
void write_csv(const std::string& path, const std::vector<TraceRow>& trace, double volts_per_celsius = 0.0);
std::string metrics_table(const RunResult& r);
std::string metrics_json(const RunResult& r, const std::string& scenario, const Board& board);
// w, y and u against time, in the style of the paper's figures (runs gnuplot).
void write_plot(const std::string& png, const std::vector<TraceRow>& trace, const std::string& title);

}  // namespace pssim
