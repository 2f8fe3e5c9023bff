#include "tune_cmd.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_checks.hpp"
#include "param_file.hpp"
#include "pscontrol/controller.hpp"
#include "psdesign/identify.hpp"
#include "psdesign/sampling_design.hpp"
#include "psdesign/ziegler_nichols.hpp"
#include "zn_table2.hpp"

namespace psctl {
namespace {

using nlohmann::ordered_json;

// The t_s, u_V and y_V columns of a CSV with a header line (psctl step/log, or any tool's).
psdesign::StepRecord read_step_csv(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw std::invalid_argument(path + ": cannot read the CSV file");
    std::string line;
    if (!std::getline(f, line)) throw std::invalid_argument(path + ": empty");
    std::map<std::string, int> col;
    {
        std::istringstream h(line);
        int i = 0;
        for (std::string c; std::getline(h, c, ',');) col[c] = i++;
    }
    for (const char* need : {"t_s", "u_V", "y_V"})
        if (!col.count(need)) throw std::invalid_argument(path + ": no column " + need + " in the header");
    psdesign::StepRecord r;
    for (int n = 2; std::getline(f, line); ++n) {
        if (line.empty()) continue;
        std::vector<double> v;
        std::istringstream s(line);
        for (std::string c; std::getline(s, c, ',');) {
            char* end = nullptr;
            v.push_back(std::strtod(c.c_str(), &end));
            if (end == c.c_str()) throw std::invalid_argument(path + ":" + std::to_string(n) + ": '" + c + "' is not a number");
        }
        if (int(v.size()) <= std::max({col["t_s"], col["u_V"], col["y_V"]}))
            throw std::invalid_argument(path + ":" + std::to_string(n) + ": too few columns");
        r.t.push_back(v[col["t_s"]]);
        r.u.push_back(v[col["u_V"]]);
        r.y.push_back(v[col["y_V"]]);
    }
    return r;
}

struct TuneOptions {
    std::string csv, model = "first-order";
    double tw = 0;  // 0: T
    double ts = 0;  // 0: no Table 2
    int adc_bits = 10, pwm_bits = 16;
    bool json = false;
};

// A value as the shell takes it: a point, at most three decimals, no trailing zeros ("21.74", "27").
std::string shell_number(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", v);
    std::string s = b;
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
}

// The shell commands that run one of Bengtsson's laws with a Table 1 tuning on this board (volts:
// K_P in V/V, T_I, T_D, T_v in s), and whether the firmware would take the set: its parameter ranges
// and its fixed-point headroom (the same checks as eeprom-image). kr comes last so that the sets on the
// way, from the defaults, have small gains.
struct FirmwareSet {
    std::string algo;
    std::vector<std::string> commands;
    std::string refusal;  // empty: accepted
};

FirmwareSet firmware_set(const std::string& algo, const psdesign::PidTuning& p, double ts, bool pid) {
    FirmwareSet f{algo, {}, {}};
    std::vector<std::pair<std::string, std::string>> values = {{"algo", algo}, {"tv", shell_number(ts)},
                                                               {"ti", shell_number(p.ti)}};
    if (pid) values.push_back({"td", shell_number(p.td)});
    values.push_back({"kr", shell_number(p.kp)});
    std::string file;
    for (const auto& [name, value] : values) {
        f.commands.push_back("set " + name + " " + value);
        file += name + " = " + value + "\n";
    }
    try {
        pscontrol::ParamSet set;
        pscontrol::default_params(set);
        for (const auto& e : parse_params(file, "set")) set.set(e.id, e.raw);
        pscontrol::Controller c;
        const pscontrol::Status st = c.configure(pscontrol::param_algorithm(set), pscontrol::controller_params(set));
        if (st != pscontrol::Status::ok) f.refusal = pscontrol::status_text(st);
    } catch (const std::invalid_argument& e) {  // "set:5: kr = 43.48: out of range (0.000 .. 30.000)"
        const std::string m = e.what();
        const size_t at = m.find(": ");
        f.refusal = at == std::string::npos ? m : m.substr(at + 2);
    }
    return f;
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
    return s;
}

void run_tune(const TuneOptions& o) {
    if (o.ts > 0 && o.model != "fopdt")
        throw std::invalid_argument("--ts: Bengtsson's Table 2 needs the dead time of a fit with --model fopdt");
    const auto rec = read_step_csv(o.csv);
    const auto kind = o.model == "fopdt" ? psdesign::ModelKind::fopdt : psdesign::ModelKind::first_order;
    const psdesign::StepFit f = psdesign::fit_step(rec, kind);
    const double tw = o.tw > 0 ? o.tw : f.t;
    // Chamraz's inverse dynamics: T_I = T cancels the plant's pole, K_R = T / (K T_w) leaves 1 / (T_w s + 1)
    const double ti = f.t, kr = f.t / (f.k * tw);
    const double tv_e = psdesign::tv_dynamics(tw), tv_b_min = psdesign::tv_empirical_min(f.t),
                 tv_b_max = psdesign::tv_empirical_max(f.t), tv_a = psdesign::tv_shannon(f.t),
                 tv_d = psdesign::tv_amplitude(f.t, o.adc_bits);
    const bool zn = f.l > 0;
    psdesign::PidTuning pi{}, pid{};
    if (zn) pi = psdesign::zn_pi(f.k, f.l, f.t), pid = psdesign::zn_pid(f.k, f.l, f.t);
    const bool t2 = o.ts > 0;
    if (t2 && !zn)
        throw std::invalid_argument(o.csv + ": the fit finds no dead time (L = 0): no Ziegler-Nichols tuning for --ts");
    // Bengtsson's units: e in ADC counts, u in PWM counts, both over the same 0 .. 5 V
    const double k_counts = f.k * std::ldexp(1.0, o.adc_bits) / std::ldexp(1.0, o.pwm_bits);
    Table2 table{};
    std::vector<FirmwareSet> fw;
    if (t2) {
        table = table2(psdesign::zn_pi(k_counts, f.l, f.t), psdesign::zn_pid(k_counts, f.l, f.t), o.ts);
        fw = {firmware_set("euler-pi", pi, o.ts, false), firmware_set("euler-pid", pid, o.ts, true),
              firmware_set("bilinear-pi", pi, o.ts, false), firmware_set("bilinear-pid", pid, o.ts, true)};
    }
    if (o.json) {
        ordered_json j;
        j["model"] = o.model;
        j["fit"] = {{"k", f.k}, {"t_s", f.t}, {"l_s", f.l}, {"y0_V", f.y0}, {"t_step_s", f.t_step},
                    {"u0_V", f.u0}, {"u1_V", f.u1}, {"fit_pct", f.fit_pct}, {"rms_residual_V", f.rms_residual},
                    {"samples", f.samples}};
        j["ps"] = {{"tw_s", tw}, {"kr", kr}, {"ti_s", ti}, {"tv_s", tv_e}};
        j["sampling_rules"] = {{"a_shannon_s", tv_a}, {"b_min_s", tv_b_min}, {"b_max_s", tv_b_max},
                               {"d_amplitude_s", tv_d}, {"e_dynamics_s", tv_e}};
        if (zn) {
            j["zn_pi"] = {{"kp", pi.kp}, {"ti_s", pi.ti}};
            j["zn_pid"] = {{"kp", pid.kp}, {"ti_s", pid.ti}, {"td_s", pid.td}};
        }
        if (t2) {
            ordered_json t = {{"ts_s", o.ts}, {"adc_bits", o.adc_bits}, {"pwm_bits", o.pwm_bits},
                              {"gain_counts", k_counts}};
            add_table2_json(t, table);
            j["table2"] = t;
            ordered_json fj;
            for (const auto& s : fw) {
                fj[s.algo] = {{"commands", s.commands}, {"accepted", s.refusal.empty()}};
                if (!s.refusal.empty()) fj[s.algo]["refusal"] = s.refusal;
            }
            j["firmware"] = fj;
        }
        std::cout << j.dump(2) << "\n";
        return;
    }
    std::printf("%s fit of %s (%d samples, step %.3f -> %.3f V at t = %.3f s)\n", o.model.c_str(), o.csv.c_str(),
                f.samples, f.u0, f.u1, f.t_step);
    std::printf("  K = %.4f   T = %.4f s   L = %.4f s   y0 = %.3f V\n", f.k, f.t, f.l, f.y0);
    std::printf("  fit %.1f %% (100 = exact), rms residual %.2f mV\n\n", f.fit_pct, f.rms_residual * 1000);
    std::printf("Chamraz & Balogh PS (inverse dynamics, T_w = %.4g s):\n", tw);
    std::printf("  kr = %.3f   ti = %.3f   tv = %.3f      # T_I = T, K_R = T / (K T_w), T_v = 0.22 T_w (rule e)\n",
                kr, ti, tv_e);
    std::printf("  sample-time rules: (a) Shannon %.3g s, (b) %.3g .. %.3g s, (d) amplitude (%d bits) %.3g s, (e) <= %.3g s\n\n",
                tv_a, tv_b_min, tv_b_max, o.adc_bits, tv_d, tv_e);
    if (zn) {
        std::printf("Ziegler-Nichols step response (Bengtsson Table 1):\n");
        std::printf("  PI:  Kp = %.4g   Ti = %.4g s\n", pi.kp, pi.ti);
        std::printf("  PID: Kp = %.4g   Ti = %.4g s   Td = %.4g s\n", pid.kp, pid.ti, pid.td);
        if (!t2) {
            std::printf("  integer coefficients: psctl design zn --gain %.6g --deadtime %.4g --timeconst %.4g --ts TS\n",
                        f.k, f.l, f.t);
            return;
        }
        std::printf("\nIn Bengtsson's units (e in %d-bit ADC counts, u in %d-bit PWM counts): K = %.6g, T_s = %.4g s\n",
                    o.adc_bits, o.pwm_bits, k_counts, o.ts);
        std::printf("  (psctl design zn --gain %.6g --deadtime %.4g --timeconst %.4g --ts %.4g)\n", k_counts, f.l, f.t,
                    o.ts);
        print_table2(table);
        std::printf("\nOn this board (volts: kr = Kp in V/V, ti, td and tv in s), the shell's commands:\n");
        for (const auto& s : fw) {
            std::printf("  %-13s %s\n", (s.algo + ":").c_str(), joined(s.commands, "; ").c_str());
            if (!s.refusal.empty()) std::printf("  %-13s (the firmware refuses this set: %s)\n", "", s.refusal.c_str());
        }
    } else {
        std::printf("Ziegler-Nichols needs a dead time: fit with --model fopdt.\n");
    }
}

}  // namespace

void add_tune_command(CLI::App& app) {
    auto to = std::make_shared<TuneOptions>();
    auto* tune = app.add_subcommand("tune", "identify K, T (L) from a step CSV and propose parameters");
    tune->add_option("--csv", to->csv, "a step record with columns t_s, u_V, y_V (psctl step)")->required();
    tune->add_option("--model", to->model, "first-order | fopdt")->capture_default_str()->check(CLI::IsMember({"first-order", "fopdt"}));
    tune->add_option("--tw", to->tw, "desired closed-loop time constant T_w for the PS [s] (default: T)")->check(positive());
    tune->add_option("--adc-bits", to->adc_bits, "ADC resolution for rule (d) and the counts of --ts")->capture_default_str()->check(between(1, 24));
    auto* ts = tune->add_option("--ts", to->ts, "sample time T_s [s]: Bengtsson's Table 2 in counts, and the firmware's commands (--model fopdt)")
                   ->check(positive());
    tune->add_option("--pwm-bits", to->pwm_bits, "PWM resolution of Bengtsson's u counts (with --ts)")->capture_default_str()
        ->check(between(1, 24))->needs(ts);
    tune->add_flag("--json", to->json, "one JSON object instead of the text");
    tune->callback([to] { run_tune(*to); });

}

}  // namespace psctl
