// The heating study's outputs: a progress line per run, the results in Markdown (the tables
// docs/heating.md shows) and one gnuplot PNG per test with every law.
#pragma once
#include <string>
#include <vector>

#include "heating_metrics.hpp"
#include "heating_plan.hpp"

namespace psstudy {

struct Outcome {
    Run run;
    int exit_status = -1;   // pssim's: 0 ok, 3 a command refused (docs/simulation.md)
    std::string refusal;    // pssim's line for the first refused command
    bool completed = false; // the trace covers the whole test
    double wall_s = 0;
    std::vector<TraceSample> trace;
    TestFigures figures;
};

std::string progress_summary(const Outcome& o);
// Settled, CTest's check whichever law wins: the run ends in a steady regime near the set value. Over the
// last 5 minutes: the mean within +-3 C of the set value, the oscillation not growing (at most 1.5 x that
// of the 5 minutes before, + 0.1 C), and the output not pinned at one limit (a loop that stopped acting,
// as a stale ADC once made one). Not the +-0.5 C band: the Ziegler-Nichols PID laws keep oscillating, and
// the bilinear PID ends in a period-2 cycle between the output limits (docs/heating.md); the band is a
// result in the tables.
bool settled(const Outcome& o);

void write_report(const std::string& dir, const Identified& id, const std::string& tune_text,
                  const std::vector<Outcome>& comparison, const std::vector<Outcome>& stability, double wall_s);
// heating-up.png, heating-down.png, heating-cooling.png: the nominal plant, every law (runs gnuplot).
void write_plots(const std::string& dir, const std::vector<Outcome>& comparison);

}  // namespace psstudy
