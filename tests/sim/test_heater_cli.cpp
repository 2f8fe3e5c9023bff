// pssim with Bengtsson's heating plant (--plant heater) and the application firmware held in manual:
// the open-loop step against the paper's model, the start at rest, the cold-spray perturbation, the
// sensor noise and the CSV's degree columns. Each run is a few hundred simulated seconds at most.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "psdesign/heater_plant.hpp"
#include "pssim/adc_feed.hpp"
#include "pssim/scenario.hpp"
#include "pssim/simulator.hpp"
#include "run_command.hpp"

namespace {

using psdesign::HeaterModel;
using Result = testsupport::CommandResult;

Result run_pssim(const std::string& args) { return testsupport::run_command(std::string(PSSIM_BIN) + " " + args); }

std::string tmp(const std::string& tag) { return "/tmp/pssim-heater-" + tag + "-" + std::to_string(getpid()); }

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A scenario file with these lines (the --set options do the rest).
std::string scenario(const std::string& tag, const std::string& lines) {
    const std::string f = tmp(tag + ".txt");
    std::ofstream(f) << "# heater test\n" << lines;
    return f;
}

// The CSV as columns by name; an empty cell is NaN.
struct Csv {
    std::vector<std::string> header;
    std::map<std::string, std::vector<double>> col;
    size_t rows() const { return col.empty() ? 0 : col.begin()->second.size(); }
    double at(const std::string& name, double t) const {  // the row at time t (dt steps)
        const auto& ts = col.at("t_s");
        for (size_t i = 0; i < ts.size(); ++i)
            if (ts[i] >= t - 1e-9) return col.at(name)[i];
        return NAN;
    }
};

Csv read_csv(const std::string& path) {
    Csv c;
    std::ifstream f(path);
    std::string line;
    std::getline(f, line);
    std::stringstream hs(line);
    for (std::string h; std::getline(hs, h, ',');) c.header.push_back(h);
    while (std::getline(f, line)) {
        std::vector<std::string> cells;
        size_t start = 0;
        for (size_t pos; (pos = line.find(',', start)) != std::string::npos; start = pos + 1) cells.push_back(line.substr(start, pos - start));
        cells.push_back(line.substr(start));
        for (size_t i = 0; i < c.header.size(); ++i)
            c.col[c.header[i]].push_back(i < cells.size() && !cells[i].empty() ? std::stod(cells[i]) : NAN);
    }
    return c;
}

// The firmware held in manual at m volts (three decimals, docs/protocol.md).
std::string manual(double m) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "--set mode=manual --set m=%.3f", m);
    return buf;
}

constexpr double kLsb = 5.0 / 1024.0;

}  // namespace

// Bengtsson Fig. 8 in the simulator: from rest at ambient, m = 2 V; nothing for L, then 63.2 % of
// K * u after L + T (the paper's K = 0.46, L = 9 s, T = 100 s).
TEST(PssimHeater, OpenLoopStepReaches63PercentAfterLPlusT) {
    const std::string csv = tmp("step.csv"), sc = scenario("step", "");
    const auto r = run_pssim("--plant heater --scenario " + sc + " " + manual(2.0) + " --duration 112 --dt 0.05 --csv " + csv);
    ASSERT_EQ(r.status, 0) << r.out;
    const Csv c = read_csv(csv);
    const double amb_V = HeaterModel::volts(HeaterModel::kPaperAmbientC), u = c.at("u_V", 100.0);
    EXPECT_NEAR(u, 2.0, 2 * kLsb);  // the firmware's PWM code for 2 V
    double t0 = -1;                  // the step: the firmware's first period at m
    for (size_t i = 0; i < c.rows(); ++i)
        if (c.col.at("u_V")[i] > 1.0) {
            t0 = c.col.at("t_s")[i];
            break;
        }
    ASSERT_GE(t0, 0.0);
    ASSERT_LT(t0, 0.5);  // --set is answered, then the next sample applies m
    EXPECT_NEAR(c.at("y_V", 0.0), amb_V, 1e-9);
    EXPECT_NEAR(c.at("y_V", t0 + 8.8), amb_V, 1e-4);  // the dead time
    const double rise = (c.at("y_V", t0 + 109.0) - amb_V) / (HeaterModel::kPaperK * u);
    EXPECT_NEAR(rise, 1 - std::exp(-1.0), 0.632 * 0.01) << rise;
    for (double t : {30.0, 60.0, 109.0})  // and the closed form along the way
        EXPECT_NEAR(c.at("y_V", t0 + t), amb_V + HeaterModel::kPaperK * u * (1 - std::exp(-(t - 9.0) / 100.0)), 0.002) << t;
    std::remove(csv.c_str());
    std::remove(sc.c_str());
}

// Settled, y is amb + 4.6 C per pin volt x u, and the firmware reads that within the ADC's resolution
// (a shorter T and L so that 7 T fit into 160 s).
TEST(PssimHeater, OpenLoopSettlesAtAmbientPlus46CPerPinVolt) {
    const std::string csv = tmp("settle.csv"), sc = scenario("settle", "");
    const auto r = run_pssim("--plant heater:T=20,L=2 --scenario " + sc + " " + manual(3.0) + " --duration 160 --dt 0.1 --csv " + csv);
    ASSERT_EQ(r.status, 0) << r.out;
    const Csv c = read_csv(csv);
    const double u = c.at("u_V", 159.0), expect_C = HeaterModel::kPaperAmbientC + 4.6 * u;
    EXPECT_NEAR(u, 3.0, 2 * kLsb);
    EXPECT_NEAR(c.at("y_C", 159.9), expect_C, 0.05);  // 1 LSB = 4.9 mV = 0.049 C
    EXPECT_NEAR(c.at("adc", 159.9), pssim::AdcFeed::hardware_code(HeaterModel::volts(expect_C)), 1.0);
    std::remove(csv.c_str());
    std::remove(sc.c_str());
}

// start=30 with m = u_ss(30): 30 C from t = 0; then the cold spray, -5 C at once, back with T.
TEST(PssimHeater, StartAtRestStaysThenPerturbDropsAndRecoversWithT) {
    const HeaterModel m;  // the paper's numbers, the defaults of --plant heater
    const std::string csv = tmp("spray.csv"), json = tmp("spray.json"), sc = scenario("spray", "20 perturb -5C\n");
    const auto r = run_pssim("--plant heater:start=30 --scenario " + sc + " " + manual(m.u_ss(30.0)) +
                         " --duration 121 --dt 0.05 --csv " + csv + " --json " + json);
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_TRUE(contains(r.out, "perturbations:")) << r.out;
    const Csv c = read_csv(csv);
    for (size_t i = 0; i < c.rows() && c.col.at("t_s")[i] < 20.0; ++i) {
        ASSERT_NEAR(c.col.at("y_C")[i], 30.0, 0.02) << c.col.at("t_s")[i];
        if (c.col.at("t_s")[i] > 1.0) {
            ASSERT_NEAR(c.col.at("adc")[i], 614, 1) << c.col.at("t_s")[i];  // floor(3.0 V x 204.8)
        }
    }
    const double before = c.at("y_V", 19.95), after = c.at("y_V", 20.05);
    EXPECT_NEAR(after - before, -0.5, 5e-4);  // at once (T = 100 s: 0.25 mV back in 50 ms)
    EXPECT_NEAR(c.at("adc", 20.5), pssim::AdcFeed::hardware_code(before - 0.5), 1.0);  // the firmware sees it
    // u stays at u_ss, so y returns to its rest value with T: y(20 + t) = y_rest - 0.5 e^{-t/T}
    for (double t : {10.0, 50.0, 100.0})
        EXPECT_NEAR(c.at("y_V", 20.0 + t), before - 0.5 * std::exp(-t / 100.0), 0.002) << t;
    std::ifstream jf(json);
    const auto j = nlohmann::json::parse(jf);
    ASSERT_EQ(j["perturbations"].size(), 1u);
    EXPECT_NEAR(j["perturbations"][0]["t_s"].get<double>(), 20.0, 1e-6);
    EXPECT_NEAR(j["perturbations"][0]["delta_V"].get<double>(), -0.5, 1e-12);
    EXPECT_GT(j["perturbations"][0]["max_deviation_mV"].get<double>(), 0.0);
    for (const auto& f : {csv, json, sc}) std::remove(f.c_str());
}

// --adc-noise: the same seed gives the same run, another seed another one, and every code lies within
// +-1 of the noiseless run's (noise of +-1 LSB).
TEST(PssimHeater, AdcNoiseIsReproducibleAndWithinItsBand) {
    const HeaterModel m;
    const std::string sc = scenario("noise", "");
    auto run = [&](const std::string& tag, const std::string& noise) {
        const std::string csv = tmp(tag + ".csv");
        const auto r = run_pssim("--plant heater:start=30 --scenario " + sc + " " + manual(m.u_ss(30.0)) +
                             " --duration 25 --dt 0.01 --csv " + csv + " " + noise);
        EXPECT_EQ(r.status, 0) << r.out;
        const std::string text = slurp(csv);
        std::remove(csv.c_str());
        return text;
    };
    const std::string a = run("a", "--adc-noise 1 --seed 7"), b = run("b", "--adc-noise 1 --seed 7"),
                      c = run("c", "--adc-noise 1 --seed 8"), quiet = run("q", "");
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    for (const auto& f : {std::string("a"), std::string("q")}) std::ofstream(tmp(f + ".csv")) << (f == "a" ? a : quiet);
    const Csv noisy = read_csv(tmp("a.csv")), clean = read_csv(tmp("q.csv"));
    ASSERT_EQ(noisy.rows(), clean.rows());
    int differ = 0;
    for (size_t i = 0; i < noisy.rows(); ++i) {
        // the plant itself has no noise: y as without it, within what the firmware's timing moves (the
        // operator panel prints other digits, so the main loop's work, the interrupts' latencies and
        // the output's edges differ by cycles: 1 uV in one sample of this run, 1/5000 LSB; 0 without
        // the panel)
        ASSERT_NEAR(noisy.col.at("y_V")[i], clean.col.at("y_V")[i], 1e-5) << noisy.col.at("t_s")[i];
        ASSERT_LE(std::fabs(noisy.col.at("adc")[i] - clean.col.at("adc")[i]), 1.0) << noisy.col.at("t_s")[i];
        differ += noisy.col.at("adc")[i] != clean.col.at("adc")[i];
    }
    EXPECT_GT(differ, int(noisy.rows() / 10));  // the noise acts (about half the samples move at +-1 LSB)
    for (const auto& f : {tmp("a.csv"), tmp("q.csv"), sc}) std::remove(f.c_str());
}

TEST(PssimHeater, CsvHasDegreeColumnsForTheHeaterOnly) {
    const std::string csv = tmp("cols.csv"), sc = scenario("cols", "0.05 uart log every 10\n");
    ASSERT_EQ(run_pssim("--plant heater --scenario " + sc + " " + manual(1.0) + " --duration 3 --dt 0.01 --csv " + csv).status, 0);
    const Csv h = read_csv(csv);
    EXPECT_EQ(slurp(csv).substr(0, slurp(csv).find('\n')), "t_s,y_V,u_V,adc,load,w_V,m_V,y_C,w_C");
    bool had_w = false, had_empty = false;
    for (size_t i = 0; i < h.rows(); ++i) {
        ASSERT_NEAR(h.col.at("y_C")[i], h.col.at("y_V")[i] * 10.0, 1e-3);
        const double w = h.col.at("w_V")[i], w_C = h.col.at("w_C")[i];
        ASSERT_EQ(std::isnan(w), std::isnan(w_C)) << h.col.at("t_s")[i];  // empty where w_V is
        if (!std::isnan(w)) {
            ASSERT_NEAR(w_C, w * 10.0, 1e-3);
        }
        had_w = had_w || !std::isnan(w);
        had_empty = had_empty || std::isnan(w);
    }
    EXPECT_TRUE(had_w && had_empty);
    ASSERT_EQ(run_pssim("--plant rc --scenario " + sc + " --duration 0.5 --csv " + csv).status, 0);
    EXPECT_EQ(slurp(csv).substr(0, slurp(csv).find('\n')), "t_s,y_V,u_V,adc,load,w_V,m_V");
    std::remove(csv.c_str());
    std::remove(sc.c_str());
}

TEST(PssimHeater, BadSpecsAndPerturbationsAreRefused) {
    const std::string sc = scenario("bad", "");
    auto refused = [&](const std::string& spec, const std::string& expect) {
        const auto r = run_pssim("--plant " + spec + " --scenario " + sc + " --duration 0.1");
        EXPECT_EQ(r.status, 2) << spec;
        EXPECT_TRUE(contains(r.out, "--plant " + spec + ": " + expect)) << r.out;
    };
    refused("heater:K=0", "heater K = 0: the gain must be positive");
    refused("heater:K=-1", "heater K = -1: the gain must be positive");
    refused("heater:L=-1", "heater L = -1: the dead time must not be negative");
    refused("heater:T=0", "heater T = 0: the time constant must be positive");
    refused("heater:X=1", "unknown key 'X' (keys: K, L, T, amb, start)");
    refused("heater:k=1", "unknown key 'k'");
    refused("heater:K", "'K' is not KEY=VALUE");
    refused("heater:K=abc", "heater K = 'abc' is not a number");
    refused("heater:T=inf", "heater T = 'inf' is not a finite number");
    refused("heater:K=1,K=2", "heater K given twice");
    refused("heater:", "an empty KEY=VALUE");
    refused("heater:start=20", "heater start = 20: 0..5 V on the pin holds only 25.7 .. 48.7 C");
    refused("heater:start=60", "heater start = 60: 0..5 V on the pin holds only");
    refused("heater:amb=60", "heater amb = 60: the sensor reads 0..50 C");
    EXPECT_EQ(run_pssim("--plant heater:K=0.5,L=0,T=50,amb=20,start=40 --scenario " + sc + " --duration 0.1").status, 0);

    // a C step needs a temperature; V works on any plant; a step without its unit is malformed
    const std::string c_step = scenario("c", "0.05 perturb -5C\n"), v_step = scenario("v", "0.05 perturb -0.5 V\n"),
                      no_unit = scenario("u", "0.05 perturb -5\n");
    auto r = run_pssim("--plant rc --scenario " + c_step + " --duration 0.1");
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(contains(r.out, c_step + ":2: 'perturb -5C' needs a plant whose output is a temperature")) << r.out;
    r = run_pssim("--plant fopdt:1,0.1,1 --scenario " + v_step + " --duration 0.1");
    EXPECT_EQ(r.status, 0) << r.out;
    r = run_pssim("--scenario " + no_unit + " --duration 0.1");
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(contains(r.out, no_unit + ":2: 'perturb' takes an output step with its unit")) << r.out;
    for (const char* bad : {"-1", "nan", "x"}) EXPECT_EQ(run_pssim(std::string("--adc-noise ") + bad + " --scenario " + sc + " --duration 0.1").status, 2) << bad;
    for (const auto& f : {sc, c_step, v_step, no_unit}) std::remove(f.c_str());
}

TEST(Scenario, PerturbLineTakesAStepWithItsUnit) {
    const auto sc = pssim::parse_scenario_text("20 perturb -5C\n30 perturb +0.25V\n40 perturb -2 C\n", "t");
    ASSERT_EQ(sc.events.size(), 3u);
    EXPECT_EQ(sc.events[0].kind, pssim::Event::Kind::perturb);
    EXPECT_DOUBLE_EQ(sc.events[0].value, -5.0);
    EXPECT_EQ(sc.events[0].text, "C");
    EXPECT_DOUBLE_EQ(sc.events[1].value, 0.25);
    EXPECT_EQ(sc.events[1].text, "V");
    EXPECT_DOUBLE_EQ(sc.events[2].value, -2.0);
    for (const char* bad : {"1 perturb\n", "1 perturb -5\n", "1 perturb -5K\n", "1 perturb xC\n", "1 perturb C\n",
                            "1 perturb -5 C V\n"})
        EXPECT_THROW(pssim::parse_scenario_text(bad, "t"), pssim::InputError) << bad;
}
