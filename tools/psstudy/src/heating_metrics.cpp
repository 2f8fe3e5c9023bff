#include "heating_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace psstudy {

TestFigures test_figures(const std::vector<TraceSample>& trace, const TestWindow& w) {
    TestFigures f;
    const double end = w.event_s + w.length_s, tail = end - kTailS;
    const double sign = w.kind == TestKind::step_down ? -1.0 : 1.0;  // the side the set value lies on
    const double step = w.to_C - w.from_C;
    double lo = 1e9, hi = -1e9, lo0 = 1e9, hi0 = -1e9, tail_sum = 0, tail_n = 0, last_out = -1, prev_t = NAN, prev_m = NAN, t10 = -1, t90 = -1, lowest = 1e9;
    bool dip_seen = false, first = true;
    for (const TraceSample& s : trace) {
        if (s.t_s < w.event_s && !std::isnan(s.m_V)) prev_m = s.m_V;  // the output before the event
        if (s.t_s < w.event_s || s.t_s > end) continue;
        const double rel = s.t_s - w.event_s, err = w.to_C - s.y_C;
        if (!first) f.iae_Cs += std::fabs(err) * (s.t_s - prev_t);  // rectangle: the trace step is small
        first = false;
        prev_t = s.t_s;
        if (std::fabs(err) > kBandC) last_out = rel;
        if (s.t_s >= tail) lo = std::min(lo, s.y_C), hi = std::max(hi, s.y_C), tail_sum += s.y_C, ++tail_n;
        else if (s.t_s >= tail - kTailS) lo0 = std::min(lo0, s.y_C), hi0 = std::max(hi0, s.y_C);
        if (!std::isnan(s.m_V)) {
            if (s.t_s >= tail) {
                f.m_tail_lo_V = std::isnan(f.m_tail_lo_V) ? s.m_V : std::min(f.m_tail_lo_V, s.m_V);
                f.m_tail_hi_V = std::isnan(f.m_tail_hi_V) ? s.m_V : std::max(f.m_tail_hi_V, s.m_V);
            }
            if (!std::isnan(prev_m)) f.travel_pct += std::fabs(s.m_V - prev_m) * 20.0;
            prev_m = s.m_V;
        }
        if (w.kind == TestKind::cooling) {
            lowest = std::min(lowest, s.y_C);
            if (s.y_C < w.to_C - 0.5 * w.dip_C) dip_seen = true;
            if (dip_seen && f.rise_s < 0 && s.y_C >= w.to_C - 0.1 * w.dip_C) f.rise_s = rel;
            if (f.rise_s >= 0) f.overshoot_C = std::max(f.overshoot_C, s.y_C - w.to_C);
        } else {
            const double frac = (s.y_C - w.from_C) / step;
            if (t10 < 0 && frac >= 0.1) t10 = rel;
            if (t90 < 0 && frac >= 0.9) t90 = rel;
            f.overshoot_C = std::max(f.overshoot_C, sign * (s.y_C - w.to_C));
        }
    }
    if (w.kind != TestKind::cooling && t10 >= 0 && t90 >= 0) f.rise_s = t90 - t10;
    if (last_out < w.length_s - 1e-9 && !first) f.settle_s = std::max(0.0, last_out);
    if (hi >= lo) f.osc_C = (hi - lo) / 2, f.mean_tail_C = tail_sum / tail_n;
    if (hi0 >= lo0) f.osc_before_C = (hi0 - lo0) / 2;
    return f;
}

std::vector<TraceSample> read_heater_csv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read");
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error(path + ": empty");
    std::map<std::string, size_t> col;
    {
        std::istringstream h(line);
        size_t i = 0;
        for (std::string c; std::getline(h, c, ',');) col[c] = i++;
    }
    for (const char* need : {"t_s", "y_C", "m_V"})
        if (!col.count(need)) throw std::runtime_error(path + ": no column " + need + " (not a heater trace?)");
    std::vector<TraceSample> out;
    while (std::getline(in, line)) {
        std::vector<std::string> v;
        std::istringstream s(line);
        for (std::string c; std::getline(s, c, ',');) v.push_back(c);
        while (v.size() < col.size()) v.emplace_back();
        auto num = [&](const char* name) { return v[col[name]].empty() ? NAN : std::stod(v[col[name]]); };
        out.push_back({num("t_s"), num("y_C"), num("m_V")});
    }
    return out;
}

}  // namespace psstudy
