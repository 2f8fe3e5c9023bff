#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace psstudy {
namespace {

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}
std::string seconds(double s) { return s < 0 ? "never" : fmt("%.0f", s); }

double total_iae(const std::vector<Outcome>& all, const std::string& variant, const std::string& law) {
    double sum = 0;
    for (const Outcome& o : all)
        if (o.run.plant.name == variant && o.run.law.name == law) sum += o.completed ? o.figures.iae_Cs : INFINITY;
    return sum;
}

}  // namespace

std::string progress_summary(const Outcome& o) {
    if (!o.refusal.empty()) return "refused: " + o.refusal;
    if (!o.completed) return "did not complete (pssim exit " + std::to_string(o.exit_status) + ")";
    const TestFigures& f = o.figures;
    return "overshoot " + fmt("%.2f", f.overshoot_C) + " C, in band after " + seconds(f.settle_s) + " s, osc " +
           fmt("%.2f", f.osc_C) + " C (before " + fmt("%.2f", f.osc_before_C) + "), IAE " + fmt("%.0f", f.iae_Cs) + " C s";
}

bool settled(const Outcome& o) {
    const TestFigures& f = o.figures;
    const bool pinned = !(f.m_tail_hi_V > f.m_tail_lo_V) && (f.m_tail_lo_V <= 0.0 || f.m_tail_lo_V >= 5.0);
    return o.completed && std::fabs(f.mean_tail_C - o.run.test.window.to_C) <= 3.0 &&
           f.osc_C <= 1.5 * f.osc_before_C + 0.1 && !pinned;
}

void write_report(const std::string& dir, const Identified& id, const std::string& tune_text,
                  const std::vector<Outcome>& comparison, const std::vector<Outcome>& stability, double wall_s) {
    std::ofstream md(dir + "/heating-results.md");
    if (!md) throw std::runtime_error(dir + "/heating-results.md: cannot write");
    md << "<!-- written by psstudy heating (./run study heating); do not edit: docs/heating.md explains it -->\n";
    md << "# Heating study: the tables\n\n";
    md << comparison.size() + stability.size() << " pssim runs of the application image, " << fmt("%.0f", wall_s)
       << " s wall.\n\n";
    if (!tune_text.empty()) md << "## Identification, as `psctl tune` printed it\n\n```text\n" << tune_text << "```\n\n";
    md << "Fit used: K = " << fmt("%.4f", id.k) << ", L = " << fmt("%.2f", id.l) << " s, T = " << fmt("%.1f", id.t)
       << " s. PS: T_w = " << fmt("%.1f", id.ps_tw) << " s.\n\n";
    md << "## The laws\n\n| law | firmware `algo` | K_P (V/V) | T_I (s) | T_D (s) | T_s (s) |\n|---|---|---|---|---|---|\n";
    std::vector<std::string> laws;
    for (const Outcome& o : comparison) {
        if (std::find(laws.begin(), laws.end(), o.run.law.name) != laws.end()) continue;
        laws.push_back(o.run.law.name);
        const LawSet& l = o.run.law;
        md << "| " << l.name << " | " << l.algo << " | " << fmt("%.3f", l.kr) << " | " << fmt("%.3f", l.ti) << " | "
           << fmt("%.3f", l.td) << " | " << fmt("%.1f", l.tv) << " |\n";
    }
    std::vector<std::string> variants;
    for (const Outcome& o : comparison)
        if (std::find(variants.begin(), variants.end(), o.run.plant.name) == variants.end())
            variants.push_back(o.run.plant.name);

    md << "\n## The paper's plant: every law through the three 17-minute tests\n\n"
          "| law | test | overshoot (°C) | rise (s) | within ±0.5 °C after (s) | oscillation, last 5 min (±°C) | IAE (°C·s) | output travel (% duty) |\n"
          "|---|---|---|---|---|---|---|---|\n";
    for (const std::string& law : laws)
        for (const Outcome& o : comparison) {
            if (o.run.plant.name != variants.front() || o.run.law.name != law) continue;
            const TestFigures& f = o.figures;
            if (!o.completed) {
                md << "| " << law << " | " << o.run.test.name << " | " << progress_summary(o) << " | | | | | |\n";
                continue;
            }
            md << "| " << law << " | " << o.run.test.name << " | " << fmt("%.2f", f.overshoot_C) << " | "
               << seconds(f.rise_s) << " | " << seconds(f.settle_s) << " | " << fmt("%.2f", f.osc_C) << " | "
               << fmt("%.0f", f.iae_Cs) << " | " << fmt("%.0f", f.travel_pct) << " |\n";
        }

    md << "\n## Ranking by IAE (sum over the three tests; 1 = smallest), per plant\n\n| law |";
    for (const auto& v : variants) md << " " << v << " |";
    md << "\n|---|";
    for (size_t i = 0; i < variants.size(); ++i) md << "---|";
    md << "\n";
    std::map<std::string, std::map<std::string, int>> rank;
    for (const auto& v : variants) {
        std::vector<std::pair<double, std::string>> order;
        for (const auto& l : laws) order.push_back({total_iae(comparison, v, l), l});
        std::sort(order.begin(), order.end());
        for (size_t i = 0; i < order.size(); ++i) rank[v][order[i].second] = int(i + 1);
    }
    for (const auto& l : laws) {
        md << "| " << l << " |";
        for (const auto& v : variants) md << " " << rank[v][l] << " (" << fmt("%.0f", total_iae(comparison, v, l)) << ") |";
        md << "\n";
    }
    if (variants.size() > 1) {
        md << "\n## Overshoot of the 30 → 40 °C step (°C), per plant\n\n| law |";
        for (const auto& v : variants) md << " " << v << " |";
        md << "\n|---|";
        for (size_t i = 0; i < variants.size(); ++i) md << "---|";
        md << "\n";
        for (const auto& l : laws) {
            md << "| " << l << " |";
            for (const auto& v : variants)
                for (const Outcome& o : comparison)
                    if (o.run.plant.name == v && o.run.law.name == l && o.run.test.name == "up")
                        md << " " << (o.completed ? fmt("%.2f", o.figures.overshoot_C) : "—") << " |";
            md << "\n";
        }
    }
    if (!stability.empty()) {
        md << "\n## The bilinear laws near their limits (30 → 40 °C step, paper's plant)\n\n"
              "| set | T_I (s) | T_D (s) | firmware | overshoot (°C) | oscillation, last 5 min (±°C) | IAE (°C·s) |\n"
              "|---|---|---|---|---|---|---|\n";
        for (const Outcome& o : stability) {
            const LawSet& l = o.run.law;
            md << "| " << l.name << " | " << fmt("%.2f", l.ti) << " | " << fmt("%.2f", l.td) << " | ";
            if (!o.refusal.empty()) {
                md << "refused: " << o.refusal << " | | | |\n";
                continue;
            }
            if (!o.completed) {
                md << progress_summary(o) << " | | | |\n";
                continue;
            }
            md << "taken | " << fmt("%.2f", o.figures.overshoot_C) << " | " << fmt("%.2f", o.figures.osc_C) << " | "
               << fmt("%.0f", o.figures.iae_Cs) << " |\n";
        }
    }
}

void write_plots(const std::string& dir, const std::vector<Outcome>& comparison) {
    if (comparison.empty()) return;
    const std::string variant = comparison.front().run.plant.name;
    for (const char* test : {"up", "down", "cooling"}) {
        std::vector<const Outcome*> runs;
        for (const Outcome& o : comparison)
            if (o.run.plant.name == variant && o.run.test.name == test && o.completed) runs.push_back(&o);
        if (runs.empty()) continue;
        const std::string gp = dir + "/heating-" + test + ".gp";
        std::ofstream g(gp);
        const double ev = runs.front()->run.test.window.event_s;
        g << "set terminal pngcairo size 900,640 font ',10'\nset output '" << dir << "/heating-" << test << ".png'\n"
          << "set datafile separator ','\nset multiplot layout 2,1 title 'Heating plant (Bengtsson), test " << test
          << ": every law on the firmware in simavr'\nset grid\nset key outside right\n"
          << "set ylabel 'temperature [C]'\nset xrange [0:17]\n";
        g << "plot ";
        for (size_t i = 0; i < runs.size(); ++i)
            g << (i ? ", " : "") << "'" << dir << "/runs/" << runs[i]->run.id << ".csv' every 4 using (($1-" << ev
              << ")/60):8 with lines lw 1.5 title '" << runs[i]->run.law.name << "'";
        g << "\nset ylabel 'output [% duty]'\nset xlabel 'minutes after the event'\nset yrange [0:100]\nplot ";
        for (size_t i = 0; i < runs.size(); ++i)
            g << (i ? ", " : "") << "'" << dir << "/runs/" << runs[i]->run.id << ".csv' every 4 using (($1-" << ev
              << ")/60):($7*20) with lines lw 1 title '" << runs[i]->run.law.name << "'";
        g << "\nunset multiplot\n";
        g.close();
        const std::string cmd = "gnuplot '" + gp + "' 2>'" + gp + ".log'";
        if (std::system(cmd.c_str()) != 0)
            throw std::runtime_error("gnuplot failed on " + gp + " (see " + gp + ".log)");
    }
}

}  // namespace psstudy
