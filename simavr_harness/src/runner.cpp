#include "pssim/runner.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <deque>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

namespace pssim {

namespace {

bool setpoint_of(const Event& e, double& volts) {
    if (e.kind != Event::Kind::uart) return false;
    std::istringstream s(e.text);
    std::string set, name;
    double v;
    if (!(s >> set >> name >> v) || set != "set" || name != "w") return false;
    volts = v;
    return true;
}

double y_at(const std::vector<TraceRow>& tr, double t) {
    double y = tr.empty() ? 0.0 : tr.front().y_V;
    for (const auto& r : tr) {
        if (r.t_s > t) break;
        y = r.y_V;
    }
    return y;
}

// The firmware's replies matched to the scenario's uart lines: the firmware answers each command with
// one line starting with "ok" or "err", in order (docs/protocol.md); data lines and events never start
// so, and the boot banner is not a reply. A reset loses the commands still waiting for an answer.
struct ReplyMatcher {
    bool active = true;
    std::deque<size_t> pending;        // indices into the scenario's events
    std::vector<std::string> replies;  // per event; empty: no answer (yet)

    void on_line(const std::string& line) {
        if (!active || pending.empty()) return;
        const bool reply = line.rfind("ok", 0) == 0 || line.rfind("err", 0) == 0;
        const bool banner = line.rfind("ok pscontrol ", 0) == 0 && line.size() >= 6 &&
                            line.compare(line.size() - 6, 6, " ready") == 0;
        if (!reply || banner) return;
        replies[pending.front()] = line;
        pending.pop_front();
    }
};

// The scenario as the firmware took it: refused uart lines dropped, accepted setpoints at the value
// the firmware's "ok w=V" reply names.
Scenario as_accepted(const Scenario& sc, const ReplyMatcher& m, RunResult& r) {
    Scenario out = sc;
    out.events.clear();
    for (size_t i = 0; i < sc.events.size(); ++i) {
        Event e = sc.events[i];
        const std::string& reply = m.replies[i];
        if (reply.rfind("err", 0) == 0) {
            r.refused.push_back({e.where, e.t, e.text, reply});
            continue;
        }
        double v;
        if (setpoint_of(e, v) && reply.rfind("ok w=", 0) == 0) {
            char* end = nullptr;
            const double accepted = std::strtod(reply.c_str() + 5, &end);
            if (end != reply.c_str() + 5 && std::isfinite(accepted)) e.text = "set w " + reply.substr(5);
        }
        out.events.push_back(e);
    }
    return out;
}

bool is_disturbance(const Event& e) {
    return e.kind == Event::Kind::load_on || e.kind == Event::Kind::load_off || e.kind == Event::Kind::perturb;
}

// Largest |y - w| from t0 until t_end, and the time from t0 until |y - w| stays within band (-1: never).
void deviation(const std::vector<psdesign::Sample>& samples, double t0, double t_end, double w, double band_mV,
               double& max_mV, double& recovery_s) {
    max_mV = 0;
    double last_outside = t0;
    for (const auto& p : samples) {
        if (p.t < t0 || p.t >= t_end) continue;
        const double dev = std::fabs(p.y - w) * 1000.0;
        max_mV = std::max(max_mV, dev);
        if (dev > band_mV) last_outside = p.t;
    }
    recovery_s = (last_outside >= t_end - 0.0015) ? -1 : last_outside - t0;
}

}  // namespace

double perturb_volts(const Event& e, const psdesign::Plant& plant) {
    if (e.text != "C") return e.value;
    const double scale = plant.volts_per_celsius();
    if (!(scale > 0)) {
        std::ostringstream amount;
        amount << e.value;
        throw InputError(e.where + ": 'perturb " + amount.str() + "C' needs a plant whose output is a temperature "
                         "(--plant heater); give the step in volts of the output (e.g. perturb -0.5V)");
    }
    return e.value * scale;
}

void check_perturbations(const Scenario& sc, const psdesign::Plant& plant) {
    for (const auto& e : sc.events) {
        if (e.kind != Event::Kind::perturb) continue;
        perturb_volts(e, plant);
        if (!plant.clone()->perturb(0.0, 0.0))  // asked of a copy: the plant itself is left as it is
            throw InputError(e.where + ": this plant has no output step ('perturb')");
    }
}

RunResult run_scenario(Board& board, const Scenario& sc, double duration_s, double dt_s) {
    check_perturbations(sc, board.plant());
    RunResult r;
    const bool fixed_duration = duration_s > 0;
    const double end = fixed_duration ? duration_s : sc.end_time();
    auto matcher = std::make_shared<ReplyMatcher>();
    matcher->replies.resize(sc.events.size());
    board.uart().on_line([matcher](double, const std::string& line) { matcher->on_line(line); });
    auto run_to = [&](double t) {
        if (!board.run_until(t)) {
            r.avr_stopped = true;
            return false;
        }
        if (!board.pwm().strict_failure().empty()) {
            r.strict_failure = board.pwm().strict_failure();
            return false;
        }
        return true;
    };
    for (size_t i = 0; i < sc.events.size(); ++i) {
        const Event& e = sc.events[i];
        if (e.t > end) break;
        if (e.kind == Event::Kind::end && fixed_duration) continue;  // --duration decides
        if (!run_to(e.t)) break;
        switch (e.kind) {
            case Event::Kind::uart:
                board.uart().send_line(e.text, e.t);
                matcher->pending.push_back(i);
                break;
            case Event::Kind::load_on: board.set_load(true, e.value); break;
            case Event::Kind::load_off: board.set_load(false, 0); break;
            case Event::Kind::adc: board.adc().set_constant(uint8_t(e.channel), e.value); break;
            case Event::Kind::button_press: board.set_button(e.channel, true); break;
            case Event::Kind::button_release: board.set_button(e.channel, false); break;
            case Event::Kind::perturb: board.perturb(perturb_volts(e, board.plant())); break;
            case Event::Kind::power_cycle:
                board.power_cycle();
                matcher->pending.clear();
                break;
            case Event::Kind::reset:
                board.sim().external_reset();
                matcher->pending.clear();
                break;
            case Event::Kind::end: break;
        }
        if (e.kind == Event::Kind::end) break;
    }
    if (!r.avr_stopped && r.strict_failure.empty()) run_to(end);
    r.end_s = board.sim().time();
    matcher->active = false;  // the listener stays registered with the board's UART
    Scenario accepted = as_accepted(sc, *matcher, r);
    for (auto& e : accepted.events)  // the metrics see every step in volts
        if (e.kind == Event::Kind::perturb) e.value = perturb_volts(e, board.plant()), e.text = "V";
    compute_metrics(accepted, board.trace(dt_s), r);
    return r;
}

void compute_metrics(const Scenario& sc, const std::vector<TraceRow>& trace, RunResult& r) {
    std::vector<psdesign::Sample> samples;
    samples.reserve(trace.size());
    for (const auto& t : trace) samples.push_back({t.t_s, t.y_V});
    const double end = trace.empty() ? 0.0 : trace.back().t_s + 1e-9;
    // event times bound each window
    std::vector<double> bounds;
    for (const auto& e : sc.events) {
        double v;
        if (setpoint_of(e, v) || is_disturbance(e)) bounds.push_back(e.t);
    }
    auto next_bound = [&](double t) {
        for (double b : bounds)
            if (b > t + 1e-12) return std::min(b, end);
        return end;
    };
    double w = 0.0, last_step = 0.0;
    for (const auto& e : sc.events) {
        double v;
        if (e.t > end) break;
        if (setpoint_of(e, v)) {
            StepResult s{e.t, w, v, {}};
            const double y0 = y_at(trace, e.t);
            s.from_V = y0;
            s.m = psdesign::step_metrics(samples, e.t, next_bound(e.t), y0, v);
            last_step = std::fabs(v - y0);
            w = v;
            r.steps.push_back(s);
        } else if (e.kind == Event::Kind::load_on || e.kind == Event::Kind::load_off) {
            LoadResult l{e.t, e.kind == Event::Kind::load_on, e.value, 0, 0, -1};
            l.band_mV = last_step > 0 ? 10.0 * last_step : 30.0;
            deviation(samples, e.t, next_bound(e.t), w, l.band_mV, l.max_deviation_mV, l.recovery_s);
            r.loads.push_back(l);
        } else if (e.kind == Event::Kind::perturb) {
            PerturbResult p{e.t, e.value, 0, last_step > 0 ? 10.0 * last_step : 30.0, -1};
            deviation(samples, e.t, next_bound(e.t), w, p.band_mV, p.max_deviation_mV, p.recovery_s);
            r.perturbations.push_back(p);
        }
    }
}

void write_csv(const std::string& path, const std::vector<TraceRow>& trace, double volts_per_celsius) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw InputError(path + ": cannot write the CSV file");
    const bool celsius = volts_per_celsius > 0;  // new columns at the end: existing readers keep working
    std::fputs(celsius ? "t_s,y_V,u_V,adc,load,w_V,m_V,y_C,w_C\n" : "t_s,y_V,u_V,adc,load,w_V,m_V\n", f);
    auto value = [f](const char* fmt, double v, bool last) {
        if (!std::isnan(v)) std::fprintf(f, fmt, v);
        std::fputc(last ? '\n' : ',', f);
    };
    for (const auto& r : trace) {
        std::fprintf(f, "%.6f,%.6f,%.6f,%u,%d,", r.t_s, r.y_V, r.u_V, r.adc, r.load ? 1 : 0);
        value("%.4f", r.w_V, false);
        value("%.4f", r.m_V, !celsius);
        if (celsius) {
            value("%.4f", r.y_V / volts_per_celsius, false);
            value("%.3f", r.w_V / volts_per_celsius, true);
        }
    }
    std::fclose(f);
}

std::string metrics_table(const RunResult& r) {
    std::ostringstream o;
    char buf[256];
    if (r.steps.empty()) o << "setpoint steps: none (no 'set w' line in the scenario)\n";
    else o << "setpoint steps:\n    t [s]  from -> to [V]  overshoot   rise 10-90  settle 2%  settle 1%  ss error  ripple\n";
    for (const auto& s : r.steps) {
        std::snprintf(buf, sizeof buf, "  %7.3f  %5.3f -> %5.3f  %8.2f%%  %9.3f s %8.3f s %8.3f s %6.1f mV %5.1f mV\n", s.t_s,
                      s.from_V, s.to_V, s.m.overshoot_pct, s.m.rise_s, s.m.settling_2pct_s, s.m.settling_1pct_s,
                      s.m.ss_error * 1000.0, s.m.ripple * 1000.0);
        o << buf;
    }
    if (!r.refused.empty()) {
        o << "refused by the firmware (not in the metrics):\n";
        for (const auto& f : r.refused) o << "  " << f.where << ": '" << f.command << "' -> " << f.reply << "\n";
    }
    if (!r.loads.empty()) {
        o << "load events:\n    t [s]  load        max deviation  band     recovery\n";
        for (const auto& l : r.loads) {
            std::snprintf(buf, sizeof buf, "  %7.3f  %-10s  %9.1f mV  %5.1f mV  %7.3f s\n", l.t_s,
                          l.on ? (std::to_string(int(l.ohms)) + " ohm").c_str() : "off", l.max_deviation_mV, l.band_mV,
                          l.recovery_s);
            o << buf;
        }
    }
    if (!r.perturbations.empty()) {
        o << "perturbations:\n    t [s]  step        max deviation  band     recovery\n";
        for (const auto& p : r.perturbations) {
            std::snprintf(buf, sizeof buf, "  %7.3f  %+7.3f V   %9.1f mV  %5.1f mV  %7.3f s\n", p.t_s, p.delta_V,
                          p.max_deviation_mV, p.band_mV, p.recovery_s);
            o << buf;
        }
    }
    return o.str();
}

std::string metrics_json(const RunResult& r, const std::string& scenario, const Board& board) {
    nlohmann::ordered_json j;
    j["scenario"] = scenario;
    j["end_s"] = r.end_s;
    j["steps"] = nlohmann::ordered_json::array();
    for (const auto& s : r.steps)
        j["steps"].push_back({{"t_s", s.t_s},
                              {"from_V", s.from_V},
                              {"to_V", s.to_V},
                              {"overshoot_pct", s.m.overshoot_pct},
                              {"rise_s", s.m.rise_s},
                              {"settling_2pct_s", s.m.settling_2pct_s},
                              {"settling_1pct_s", s.m.settling_1pct_s},
                              {"ss_error_mV", s.m.ss_error * 1000.0},
                              {"ripple_mV", s.m.ripple * 1000.0}});
    j["refused"] = nlohmann::ordered_json::array();
    for (const auto& f : r.refused)
        j["refused"].push_back({{"where", f.where}, {"t_s", f.t_s}, {"command", f.command}, {"reply", f.reply}});
    j["loads"] = nlohmann::ordered_json::array();
    for (const auto& l : r.loads)
        j["loads"].push_back({{"t_s", l.t_s},
                              {"on", l.on},
                              {"ohms", l.ohms},
                              {"max_deviation_mV", l.max_deviation_mV},
                              {"band_mV", l.band_mV},
                              {"recovery_s", l.recovery_s}});
    j["perturbations"] = nlohmann::ordered_json::array();
    for (const auto& p : r.perturbations)
        j["perturbations"].push_back({{"t_s", p.t_s},
                                      {"delta_V", p.delta_V},
                                      {"max_deviation_mV", p.max_deviation_mV},
                                      {"band_mV", p.band_mV},
                                      {"recovery_s", p.recovery_s}});
    Board& b = const_cast<Board&>(board);
    const StackReport st = b.sim().stack_report();
    j["stack"] = {{"bss_end", st.bss_end}, {"high_water", st.high_water}, {"free_bytes", st.free_bytes()},
                  {"overflow", st.overflowed}};
    j["cycles"] = b.sim().cycles();
    j["avr_stopped"] = r.avr_stopped;
    j["warnings"] = b.sim().warnings();
    return j.dump(2);
}

void write_plot(const std::string& png, const std::vector<TraceRow>& trace, const std::string& title) {
    char tmpl[] = "/tmp/pssim-plot-XXXXXX";
    const int fd = mkstemp(tmpl);
    if (fd < 0) throw std::runtime_error("cannot create a temporary file for gnuplot");
    close(fd);
    write_csv(tmpl, trace);
    bool have_w = false;
    for (const auto& r : trace) have_w = have_w || !std::isnan(r.w_V);
    const std::string w_plot = have_w ? "'' using 1:6 with lines dt 2 lw 2 lc 'black' title 'w (setpoint)', " : "";
    const std::string script =
        "set terminal pngcairo size 1000,560 noenhanced font ',10'\n"
        "set output '" + png + "'\n"
        "set datafile separator ','\nset key autotitle columnhead\nset key top right\nset grid\n"
        "set title '" + title + "'\nset xlabel 't [s]'\nset ylabel 'V'\nset yrange [-0.1:5.2]\n"
        "plot '" + std::string(tmpl) + "' using 1:3 with lines lc rgb '#a0c0ff' title 'u (mean PWM voltage)', " + w_plot +
        "'' using 1:2 with lines lw 2 lc 'red' title 'y (capacitor voltage)'\n";
    std::FILE* g = popen("gnuplot", "w");
    if (!g) throw std::runtime_error("gnuplot not found (apt-get install gnuplot-nox)");
    std::fputs(script.c_str(), g);
    const int rc = pclose(g);
    std::remove(tmpl);
    if (rc != 0) throw std::runtime_error("gnuplot failed writing " + png);
}

}  // namespace pssim
