#include "design_cmd.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <nlohmann/json.hpp>

#include "cli_checks.hpp"
#include "psdesign/closed_loop.hpp"
#include "psdesign/sampling_design.hpp"
#include "psdesign/ziegler_nichols.hpp"
#include "zn_table2.hpp"

namespace psctl {
namespace {

using nlohmann::ordered_json;

struct ZnOptions {
    double gain = 0, deadtime = 0, timeconst = 0, ts = 0;
    bool json = false;
};

struct RcOptions {
    double timeconst = 0.5, vref = 5.0, tw = 0.5, top = 0.030, duty = 0.5;
    int adc_bits = 10;
    bool json = false;
};

ordered_json tuning_json(const psdesign::PidTuning& t, bool pid) {
    ordered_json j = {{"kp", t.kp}, {"ti_s", t.ti}};
    if (pid) j["td_s"] = t.td;
    return j;
}

void run_zn(const ZnOptions& o) {
    const auto pi = psdesign::zn_pi(o.gain, o.deadtime, o.timeconst);
    const auto pid = psdesign::zn_pid(o.gain, o.deadtime, o.timeconst);
    const Table2 t2 = table2(pi, pid, o.ts);
    if (o.json) {
        ordered_json j;
        j["input"] = {{"gain", o.gain}, {"deadtime_s", o.deadtime}, {"timeconst_s", o.timeconst},
                      {"ts_s", o.ts}};
        j["pi"] = tuning_json(pi, false);
        j["pid"] = tuning_json(pid, true);
        add_table2_json(j, t2);
        std::cout << j.dump(2) << "\n";
        return;
    }
    std::printf("Ziegler-Nichols step response: K = %.6g, L = %.6g s, T = %.6g s, Ts = %.6g s\n\n",
                o.gain, o.deadtime, o.timeconst, o.ts);
    std::printf("  %-4s Kp = %-12.6g Ti = %-10.6g s\n", "PI", pi.kp, pi.ti);
    std::printf("  %-4s Kp = %-12.6g Ti = %-10.6g s  Td = %.6g s\n\n", "PID", pid.kp, pid.ti, pid.td);
    print_table2(t2);
}

void run_rc(const RcOptions& o) {
    using namespace psdesign;
    const double t = o.timeconst, lsb = o.vref / std::ldexp(1.0, o.adc_bits);
    const double tv_e = tv_dynamics(o.tw);
    const double m = o.duty * o.vref;
    ordered_json j;
    j["input"] = {{"timeconst_s", t}, {"vref_V", o.vref}, {"adc_bits", o.adc_bits}, {"tw_s", o.tw},
                  {"top_s", o.top}, {"duty", o.duty}};
    j["lsb_V"] = lsb;
    j["sampling"] = {{"a_shannon_s", tv_shannon(t)},
                     {"b_empirical_min_s", tv_empirical_min(t)},
                     {"b_empirical_max_s", tv_empirical_max(t)},
                     {"d_amplitude_s", tv_amplitude(t, o.adc_bits)},
                     {"e_dynamics_s", tv_e},
                     {"t_reg_eps1_s", t_reg_paper(o.tw, tv_e, 1.0)},
                     {"t_reg_eps0_s", t_reg_paper(o.tw, tv_e, 0.0)}};
    j["pwm"] = {{"top_suppress_10x_s", pwm_period_for_suppression(t, 10.0)},
                {"top_suppress_100x_s", pwm_period_for_suppression(t, 100.0)},
                {"ripple_paper_V", ripple_paper(o.vref, m, t, o.top)},
                {"ripple_exact_V", ripple_exact(o.vref, o.duty, t, o.top)},
                {"top_lsb_half_paper_s", pwm_period_for_deviation_paper(o.vref, m, t, lsb / 2.0)},
                {"top_ripple_1lsb_exact_s", pwm_period_for_ripple_exact(o.vref, o.duty, t, lsb)}};
    if (o.json) {
        std::cout << j.dump(2) << "\n";
        return;
    }
    const auto& s = j["sampling"];
    const auto& p = j["pwm"];
    std::printf("RC plant T = %.6g s, Vref = %.6g V, %d-bit ADC (LSB %.3f mV), Tw = %.6g s\n\n", t, o.vref,
                o.adc_bits, lsb * 1e3, o.tw);
    std::printf("Sampling period T_v (Chamraz 3.3):\n");
    std::printf("  (a) Shannon, pi T                 %10.4f s\n", s["a_shannon_s"].get<double>());
    std::printf("  (b) empirical, T/10 .. T/6        %10.4f .. %.4f s\n", s["b_empirical_min_s"].get<double>(),
                s["b_empirical_max_s"].get<double>());
    std::printf("  (d) amplitude, T LSB / Vref       %10.4f ms\n", s["d_amplitude_s"].get<double>() * 1e3);
    std::printf("  (e) dynamics, 0.22 Tw             %10.4f s\n", tv_e);
    std::printf("      t_reg eps=1 (2.84 Tw + Tv)    %10.4f s\n", s["t_reg_eps1_s"].get<double>());
    std::printf("      t_reg eps=0 (5 Tw)            %10.4f s\n\n", s["t_reg_eps0_s"].get<double>());
    std::printf("PWM period T_OP (Chamraz 3.5):\n");
    std::printf("  corner suppressed 10x             %10.4f s\n", p["top_suppress_10x_s"].get<double>());
    std::printf("  corner suppressed 100x            %10.4f ms\n", p["top_suppress_100x_s"].get<double>() * 1e3);
    std::printf("  ripple at T_OP = %.4g ms, duty %.2f: paper %.2f mV, exact %.2f mV\n", o.top * 1e3, o.duty,
                p["ripple_paper_V"].get<double>() * 1e3, p["ripple_exact_V"].get<double>() * 1e3);
    std::printf("  T_OP for deviation LSB/2 (paper)  %10.4f ms\n", p["top_lsb_half_paper_s"].get<double>() * 1e3);
    std::printf("  T_OP for 1 LSB pk-pk (exact)      %10.4f ms\n", p["top_ripple_1lsb_exact_s"].get<double>() * 1e3);
}

struct LoopOptions {
    double kr = 1.0, ti = 0.5, tv = 0.11, timeconst = 0.5, w = 3.0, duration = 8.0;
    std::string csv;
    bool json = false;
};

// The closed-loop reference table: the PS law (forward rectangle, as eq. 4) and, for comparison, the
// backward-rectangle variant, for eps = 0, 0.5, 1 against the paper's t_reg.
void run_loop(const LoopOptions& o) {
    using namespace psdesign;
    ordered_json rows = ordered_json::array();
    std::FILE* csv = o.csv.empty() ? nullptr : std::fopen(o.csv.c_str(), "w");
    if (!o.csv.empty() && !csv) throw std::runtime_error("cannot write " + o.csv);
    if (csv) std::fprintf(csv, "variant,eps,t_s,w_V,y_V,u_V\n");
    for (int backward = 0; backward < 2; ++backward) {
        for (double eps : {0.0, 0.5, 1.0}) {
            LoopConfig c;
            c.kp = o.kr;
            c.ti = o.ti;
            c.tv = o.tv;
            c.eps = eps;
            c.plant_t = o.timeconst;
            c.setpoints = {{0.0, o.w}};
            c.duration = o.duration;
            std::vector<TracePoint> tr;
            if (!backward) {
                tr = simulate_loop(c);
            } else {
                double m = 0, e1 = 0;
                tr = simulate_loop(c, [&](double w, double y) {
                    const double e = w - y;
                    m = std::min(c.u_max, std::max(0.0, m + o.kr * (e - e1) + o.kr * o.tv / o.ti * e));
                    e1 = e;
                    return m;
                });
            }
            const auto m = step_metrics(output_samples(tr), 0.0, o.duration, 0.0, o.w);
            const double tw = o.timeconst;  // K_R = 1, T_I = T: T_w = T (inverse dynamics)
            rows.push_back({{"variant", backward ? "backward" : "forward"},
                            {"eps", eps},
                            {"overshoot_pct", m.overshoot_pct},
                            {"rise_s", m.rise_s},
                            {"settling_2pct_s", m.settling_2pct_s},
                            {"settling_1pct_s", m.settling_1pct_s},
                            {"t_reg_paper_s", t_reg_paper(tw, o.tv, eps)}});
            if (csv)
                for (const auto& p : tr)
                    std::fprintf(csv, "%s,%g,%.4f,%.6f,%.6f,%.6f\n", backward ? "backward" : "forward", eps, p.t,
                                 p.w, p.y, p.u);
        }
    }
    if (csv) std::fclose(csv);
    if (o.json) {
        std::cout << rows.dump(2) << "\n";
        return;
    }
    std::printf("PS on the ideal RC: K_R = %g, T_I = %g s, T_v = %g s, T = %g s, step 0 -> %g V\n", o.kr, o.ti, o.tv,
                o.timeconst, o.w);
    std::printf("  integral    eps  overshoot  rise 10-90  settle 2%%  settle 1%%  paper t_reg\n");
    for (const auto& r : rows)
        std::printf("  %-9s %5.2f %9.2f%% %9.3f s %8.3f s %8.3f s %9.3f s\n",
                    r["variant"].get<std::string>().c_str(), r["eps"].get<double>(), r["overshoot_pct"].get<double>(),
                    r["rise_s"].get<double>(), r["settling_2pct_s"].get<double>(), r["settling_1pct_s"].get<double>(),
                    r["t_reg_paper_s"].get<double>());
    std::printf("  (forward = eq. 4: e(n-1) in the integral, the firmware's law; backward = e(n), for comparison)\n");
}

}  // namespace

void add_design_commands(CLI::App& app) {
    auto* design = app.add_subcommand("design", "offline design calculations (no board needed)");
    design->require_subcommand(1);

    auto zn = std::make_shared<ZnOptions>();
    auto* czn = design->add_subcommand("zn", "Ziegler-Nichols PI/PID and Bengtsson's integer coefficients");
    czn->add_option("--gain", zn->gain, "open-loop gain K (output units per input unit)")->required();
    czn->add_option("--deadtime", zn->deadtime, "dead time L [s]")->required()->check(positive());
    czn->add_option("--timeconst", zn->timeconst, "time constant T [s]")->required()->check(positive());
    czn->add_option("--ts", zn->ts, "sample time Ts [s]")->required()->check(positive());
    czn->add_flag("--json", zn->json, "one JSON object instead of the table");
    czn->callback([zn] { run_zn(*zn); });

    auto rc = std::make_shared<RcOptions>();
    auto* crc = design->add_subcommand("rc", "sampling-period and PWM-period rules for an RC plant");
    crc->add_option("--timeconst", rc->timeconst, "plant time constant T [s]")->capture_default_str()->check(positive());
    crc->add_option("--vref", rc->vref, "ADC reference = PWM span [V]")->capture_default_str()->check(positive());
    crc->add_option("--adc-bits", rc->adc_bits, "ADC resolution [bits]")->capture_default_str()->check(between(1, 24));
    crc->add_option("--tw", rc->tw, "desired control dynamics T_w [s]")->capture_default_str()->check(positive());
    crc->add_option("--top", rc->top, "PWM period for the ripple check [s]")->capture_default_str()->check(positive());
    crc->add_option("--duty", rc->duty, "duty cycle for the ripple check")->capture_default_str()->check(between(0.0, 1.0));
    crc->add_flag("--json", rc->json, "one JSON object instead of the table");
    crc->callback([rc] { run_rc(*rc); });

    auto lp = std::make_shared<LoopOptions>();
    auto* clp = design->add_subcommand("loop", "closed-loop reference: PS on the ideal RC (Chamraz Fig. 12)");
    clp->add_option("--kr", lp->kr, "controller gain K_R")->capture_default_str()->check(positive());
    clp->add_option("--ti", lp->ti, "integral time T_I [s]")->capture_default_str()->check(positive());
    clp->add_option("--tv", lp->tv, "sampling period T_v [s]")->capture_default_str()->check(positive());
    clp->add_option("--timeconst", lp->timeconst, "plant time constant T [s]")->capture_default_str()->check(positive());
    clp->add_option("--w", lp->w, "setpoint step [V]")->capture_default_str()->check(between(0.0, 5.0));
    clp->add_option("--duration", lp->duration, "simulated time [s]")->capture_default_str()->check(positive());
    clp->add_option("--csv", lp->csv, "write the traces (variant,eps,t_s,w_V,y_V,u_V)");
    clp->add_flag("--json", lp->json, "one JSON array instead of the table");
    clp->callback([lp] { run_loop(*lp); });
}

}  // namespace psctl
