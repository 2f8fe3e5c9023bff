// What the heating study runs: the laws (from psctl tune's identification), the paper's three 17-minute
// tests, the plant variants beyond the paper, and the stability probes of the bilinear laws. Each run is
// one pssim invocation on the real application image; this file only says what it is.
#pragma once
#include <string>
#include <vector>

#include "heating_metrics.hpp"

namespace psstudy {

struct LawSet {
    std::string name;   // as the tables print it
    std::string algo;   // the firmware's `set algo` choice
    double kr, ti, td, tv;
};

struct Identified {      // psctl tune --model fopdt --json (fit, zn_pi, zn_pid) and the PS proposal
    double k, l, t;
    double pi_kp, pi_ti, pid_kp, pid_ti, pid_td;
    double ps_kr, ps_ti, ps_tw;
};
// Reads psctl tune's JSON (the one with --tw for the PS); throws std::runtime_error naming the file.
Identified read_tune_json(const std::string& path, const std::string& ps_path);

constexpr double kTs = 4.4;  // Bengtsson's sampling period (= his PWM period), every law
// The KT4's autotuned P = 22.2 C proportional band, I = 34 s, D = 8 s, on the firmware's Euler PID:
// 100 % output (5 V) over 22.2 C of error (2.22 V at the sensor): K_P = 5 / 2.22.
constexpr double kKt4BandC = 22.2, kKt4Ti = 34, kKt4Td = 8;
std::vector<LawSet> comparison_laws(const Identified& id);

struct HeatingTest {
    std::string name;  // up, down, cooling
    TestWindow window;
};
constexpr double kEventS = 60, kLengthS = 17 * 60, kCoolingDipC = 5;
std::vector<HeatingTest> heating_tests();

// The plant as identified, or changed beyond the paper; and one loop variant: the output applied a
// whole sample late (the firmware's default eps = 1), where every other run applies it at once (eps = 0)
// as Bengtsson's interrupt does.
struct PlantVariant {
    std::string name;      // nominal, L-30%, ...
    double l_factor = 1, t_factor = 1;
    int adc_noise_lsb = 0;
    double eps = 0;
};
std::vector<PlantVariant> plant_variants(bool reduced);

struct Run {
    LawSet law;
    HeatingTest test;
    PlantVariant plant;
    std::string id;  // file-name stem: variant-test-law
};
std::vector<Run> comparison_runs(const Identified& id, bool reduced);
// The bilinear laws near and beyond what the firmware takes: K_P and T_v swept from Table 2's values.
std::vector<Run> stability_runs(const Identified& id);

// The scenario file and the pssim arguments of one run (the plant starts at rest at the test's first
// temperature, the firmware holds it in manual at the output that keeps it there, then switches to auto).
std::string scenario_text(const Run& r);
std::string plant_spec(const Run& r, const Identified& id);

}  // namespace psstudy
