#include "psdesign/closed_loop.hpp"

#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <utility>

#include "psdesign/reference_laws.hpp"

namespace psdesign {

namespace {

ControlLaw make_reference_law(const LoopConfig& c) {
    const Limits lim{0.0, c.u_max};
    switch (c.law) {
        case LawKind::ps: {
            auto law = std::make_shared<RefPs>(ps_coefficients(c.kp, c.ti, c.tv), lim);
            return [law](double w, double y) { return law->step(w - y); };
        }
        case LawKind::euler_pi:
        case LawKind::euler_pid: {
            auto law = std::make_shared<RefEuler>(
                euler_coefficients(c.kp, c.ti, c.td, c.tv, c.law == LawKind::euler_pid), lim);
            return [law](double w, double y) { return law->step(w - y); };
        }
        case LawKind::bilinear_pi:
        case LawKind::bilinear_pid: {
            auto law = std::make_shared<RefRecursive>(
                bilinear_coefficients(c.kp, c.ti, c.td, c.tv, c.law == LawKind::bilinear_pid), lim);
            return [law](double w, double y) { return law->step(w - y); };
        }
    }
    return nullptr;
}

double setpoint_at(const LoopConfig& c, double t) {
    double w = 0.0;
    for (const auto& s : c.setpoints)
        if (s.t <= t + 1e-12) w = s.w;
    return w;
}

}  // namespace

std::vector<TracePoint> simulate_loop(const LoopConfig& cfg) {
    return simulate_loop(cfg, make_reference_law(cfg));
}

std::vector<TracePoint> simulate_loop(const LoopConfig& cfg, const ControlLaw& law) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    double t = 0.0, y = 0.0, u = 0.0;
    std::deque<std::pair<double, double>> pending;  // (apply time, output)
    long n = 0, k = 0;
    std::vector<TracePoint> trace;
    auto advance = [&](double to) {
        const double target = cfg.plant_k * u;
        y = target + (y - target) * std::exp(-(to - t) / cfg.plant_t);
        t = to;
    };
    const double eps_tol = 1e-12;
    while (true) {
        const double t_sample = n * cfg.tv;
        const double t_trace = k * cfg.trace_dt;
        const double t_apply = pending.empty() ? inf : pending.front().first;
        const double te = std::min({t_sample, t_trace, t_apply});
        if (te > cfg.duration + eps_tol) break;
        advance(te);
        if (t_apply <= te + eps_tol) {
            u = pending.front().second;
            pending.pop_front();
        }
        if (t_sample <= te + eps_tol) {
            const double m = law(setpoint_at(cfg, t), y);
            if (cfg.eps <= 0.0)
                u = m;
            else
                pending.emplace_back(t + cfg.eps * cfg.tv, m);
            ++n;
        }
        if (t_trace <= te + eps_tol) {
            trace.push_back({t, setpoint_at(cfg, t), y, u});
            ++k;
        }
    }
    return trace;
}

std::vector<Sample> output_samples(const std::vector<TracePoint>& trace) {
    std::vector<Sample> s;
    s.reserve(trace.size());
    for (const auto& p : trace) s.push_back({p.t, p.y});
    return s;
}

}  // namespace psdesign
