#include "heating_plan.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "psdesign/heater_plant.hpp"

namespace psstudy {
namespace {

nlohmann::json read_json(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read (run the identification first: ./run study heating)");
    try {
        return nlohmann::json::parse(in);
    } catch (const std::exception& e) {
        throw std::runtime_error(path + ": not psctl tune's JSON: " + e.what());
    }
}

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

}  // namespace

Identified read_tune_json(const std::string& path, const std::string& ps_path) {
    const auto j = read_json(path), p = read_json(ps_path);
    try {
        const auto& fit = j.at("fit");
        return {fit.at("k"), fit.at("l_s"), fit.at("t_s"),
                j.at("zn_pi").at("kp"), j.at("zn_pi").at("ti_s"),
                j.at("zn_pid").at("kp"), j.at("zn_pid").at("ti_s"), j.at("zn_pid").at("td_s"),
                p.at("ps").at("kr"), p.at("ps").at("ti_s"), p.at("ps").at("tw_s")};
    } catch (const std::exception& e) {
        throw std::runtime_error(path + " / " + ps_path + ": a field is missing (psctl tune --model fopdt --json): " +
                                 e.what());
    }
}

std::vector<LawSet> comparison_laws(const Identified& id) {
    const double kt4_kp = psdesign::HeaterModel::kPinVolts / psdesign::HeaterModel::volts(kKt4BandC);
    return {{"Euler PI", "euler-pi", id.pi_kp, id.pi_ti, 0, kTs},
            {"Euler PID", "euler-pid", id.pid_kp, id.pid_ti, id.pid_td, kTs},
            {"bilinear PI", "bilinear-pi", id.pi_kp, id.pi_ti, 0, kTs},
            {"bilinear PID", "bilinear-pid", id.pid_kp, id.pid_ti, id.pid_td, kTs},
            {"PS (Chamraz)", "ps", id.ps_kr, id.ps_ti, 0, kTs},
            {"KT4 numbers", "euler-pid", kt4_kp, kKt4Ti, kKt4Td, kTs}};
}

std::vector<HeatingTest> heating_tests() {
    return {{"up", {TestKind::step_up, kEventS, kLengthS, 30, 40, 0}},
            {"down", {TestKind::step_down, kEventS, kLengthS, 40, 30, 0}},
            {"cooling", {TestKind::cooling, kEventS, kLengthS, 40, 40, kCoolingDipC}}};
}

std::vector<PlantVariant> plant_variants(bool reduced) {
    if (reduced) return {{"nominal", 1, 1, 0, 0}};
    return {{"nominal", 1, 1, 0, 0},  {"L-30%", 0.7, 1, 0, 0},      {"L+30%", 1.3, 1, 0, 0},
            {"T-30%", 1, 0.7, 0, 0},  {"T+30%", 1, 1.3, 0, 0},      {"noise 1 LSB", 1, 1, 1, 0},
            {"eps 1 (output a sample late)", 1, 1, 0, 1}};
}

namespace {
std::string stem(const std::string& s) {
    std::string o;
    for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? char(std::tolower(c)) : '_';
    return o;
}
}  // namespace

std::vector<Run> comparison_runs(const Identified& id, bool reduced) {
    std::vector<Run> runs;
    for (const auto& v : plant_variants(reduced))
        for (const auto& t : heating_tests())
            for (const auto& l : comparison_laws(id)) runs.push_back({l, t, v, stem(v.name + "-" + t.name + "-" + l.name)});
    return runs;
}

std::vector<Run> stability_runs(const Identified& id) {
    const HeatingTest up = heating_tests()[0];
    const PlantVariant nominal = plant_variants(true)[0];
    std::vector<Run> runs;
    auto add = [&](const std::string& algo, double kr, double ti, double td, double tv) {
        const LawSet l{algo + " kr " + fmt("%.2f", kr) + " tv " + fmt("%.1f", tv), algo, kr, ti, td, tv};
        runs.push_back({l, up, nominal, stem("stability-" + l.name)});
    };
    for (double f : {1.0, 1.15, 1.3, 1.38}) add("bilinear-pi", id.pi_kp * f, id.pi_ti, 0, kTs);  // 1.38: kr 30
    for (double f : {0.5, 0.75, 1.0}) add("bilinear-pid", id.pid_kp * f, id.pid_ti, id.pid_td, kTs);
    for (double tv : {3.0, 2.0, 1.0}) add("bilinear-pid", id.pid_kp, id.pid_ti, id.pid_td, tv);
    return runs;
}

std::string plant_spec(const Run& r, const Identified&) {
    // the plant is the paper's (pssim's heater preset); the variants scale its L and T
    psdesign::HeaterModel m;
    std::string s = "heater:start=" + fmt("%g", r.test.window.from_C);
    if (r.plant.l_factor != 1) s += ",L=" + fmt("%g", m.L * r.plant.l_factor);
    if (r.plant.t_factor != 1) s += ",T=" + fmt("%g", m.T * r.plant.t_factor);
    return s;
}

std::string scenario_text(const Run& r) {
    const psdesign::HeaterModel m;
    const TestWindow& w = r.test.window;
    std::ostringstream s;
    s << "# " << r.id << ": " << r.law.name << ", test " << r.test.name << ", plant " << r.plant.name << "\n";
    s << "0.02 uart log on\n0.03 uart mode manual\n";
    s << "0.04 uart set m " << fmt("%.3f", m.u_ss(w.from_C)) << "\n";
    // tv and ti first, kr last: each intermediate set is one the firmware takes
    s << "0.05 uart set tv " << fmt("%.3f", r.law.tv) << "\n";
    s << "0.06 uart set ti " << fmt("%.3f", r.law.ti) << "\n";
    s << "0.07 uart set td " << fmt("%.3f", r.law.td) << "\n";
    s << "0.08 uart set algo " << r.law.algo << "\n";
    s << "0.09 uart set kr " << fmt("%.3f", r.law.kr) << "\n";
    // when the output is applied: at once (Bengtsson's ISR writes the duty right after computing it) or
    // a whole T_v after the sample (the firmware's default, Chamraz's eps = 1)
    s << "0.095 uart set eps " << fmt("%.0f", r.plant.eps) << "\n";
    s << "0.10 uart set w " << fmt("%.3f", psdesign::HeaterModel::volts(w.from_C)) << "\n";
    s << "5 uart mode auto\n";
    if (w.kind == TestKind::cooling)
        s << w.event_s << " perturb -" << fmt("%g", w.dip_C) << "C\n";
    else
        s << w.event_s << " uart set w " << fmt("%.3f", psdesign::HeaterModel::volts(w.to_C)) << "\n";
    s << w.event_s + w.length_s << " end\n";
    return s.str();
}

}  // namespace psstudy
