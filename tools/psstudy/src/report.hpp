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
// Settled, CTest's check whichever law wins: the run ends in a bounded regime around the set value, every
// sample of the last 5 minutes within +-2.5 C of it and the oscillation there not growing (at most 1.5 x
// that of the 5 minutes before, + 0.1 C). Not the +-0.5 C band: Bengtsson's Ziegler-Nichols laws keep
// oscillating by about 1 C (his Fig. 9), and so they do here; the band is a result in the tables.
bool settled(const Outcome& o);

void write_report(const std::string& dir, const Identified& id, const std::string& tune_text,
                  const std::vector<Outcome>& comparison, const std::vector<Outcome>& stability, double wall_s);
// heating-up.png, heating-down.png, heating-cooling.png: the nominal plant, every law (runs gnuplot).
void write_plots(const std::string& dir, const std::vector<Outcome>& comparison);

}  // namespace psstudy
