#include "lcd_outputs.hpp"

#include <cmath>
#include <cstdlib>

namespace pssim_cli {

std::string lcd_trace_line(double t_s, const std::string& l0, const std::string& l1) {
    char t[32];
    std::snprintf(t, sizeof t, "t=%.3f |", t_s);
    std::string s = t;
    for (const std::string* l : {&l0, &l1}) {
        for (unsigned char c : *l) s += (c >= 0x20 && c < 0x7F) ? char(c) : '?';
        s += '|';
    }
    return s;
}

void check_lcd_options(const LcdOptions& o, const std::string& png_at_text, double end_s) {
    if (png_at_text.empty()) return;
    if (o.png.empty()) throw pssim::InputError("--lcd-png-at " + png_at_text + ": takes the picture --lcd-png FILE writes; give --lcd-png too");
    char* end = nullptr;
    const double t = std::strtod(png_at_text.c_str(), &end);
    if (*end || !std::isfinite(t) || t < 0)
        throw pssim::InputError("--lcd-png-at " + png_at_text + ": expected a time in simulated seconds, >= 0");
    if (end_s > 0 && t > end_s) {
        char b[64];
        std::snprintf(b, sizeof b, "%g s", end_s);
        throw pssim::InputError("--lcd-png-at " + png_at_text + ": after the end of the run (" + b + ")");
    }
}

LcdOutputs::LcdOutputs(pssim::Board& board, const LcdOptions& o) : board_(board), o_(o), trace_(nullptr, std::fclose) {
    if (!o.trace.empty()) {
        trace_.reset(std::fopen(o.trace.c_str(), "w"));
        if (!trace_) throw pssim::InputError("--lcd-trace " + o.trace + ": cannot write the file");
    }
    if (o.print || trace_)
        board.lcd().on_change([this](double t, const std::string& l0, const std::string& l1) {
            const std::string line = lcd_trace_line(t, l0, l1);
            if (o_.print) std::printf("%s\n", line.c_str());
            if (trace_) std::fprintf(trace_.get(), "%s\n", line.c_str());
        });
    if (!o.png.empty() && o.png_at >= 0)
        board.sim().at_cycle(board.sim().seconds_to_cycles(o.png_at), [this] {
            board_.lcd().write_png(o_.png);
            png_taken_ = true;
        });
}

void LcdOutputs::finish() {
    board_.lcd().flush();
    trace_.reset();
    if (o_.png.empty() || png_taken_) return;
    if (o_.png_at >= 0)
        std::fprintf(stderr, "pssim: --lcd-png-at %g: the run ended at %.3f s; %s shows the final screen\n", o_.png_at,
                     board_.sim().time(), o_.png.c_str());
    board_.lcd().write_png(o_.png);
}

}  // namespace pssim_cli
