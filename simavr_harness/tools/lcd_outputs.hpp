// pssim's LCD options: --lcd (both lines printed on every change), --lcd-trace FILE (the same lines,
// time-stamped, into a file), --lcd-png FILE (the final screen, or the one at --lcd-png-at T).
#pragma once
#include <cstdio>
#include <memory>
#include <string>

#include "pssim/board.hpp"

namespace pssim_cli {

struct LcdOptions {
    bool print = false;
    std::string trace, png;
    double png_at = -1;  // < 0: the final screen
};

// "t=1.234 |w3.000V y2.998V |m4.120V AUTO    |": the time in s and both rows, bytes outside printable
// ASCII as '?'.
std::string lcd_trace_line(double t_s, const std::string& l0, const std::string& l1);

// Throws pssim::InputError (nothing run, no file touched) for --lcd-png-at without --lcd-png, or a
// time that is negative or after the run's end (end_s <= 0: unknown).
void check_lcd_options(const LcdOptions& o, const std::string& png_at_text, double end_s);

class LcdOutputs {
public:
    LcdOutputs(pssim::Board& board, const LcdOptions& o);  // opens the trace; InputError if it cannot
    // At the end of the run: the last change reported, the trace closed, the picture written (the final
    // screen, or, with --lcd-png-at, the one taken then; the final one with a note if the run ended first).
    void finish();

private:
    pssim::Board& board_;
    LcdOptions o_;
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> trace_;
    bool png_taken_ = false;
};

}  // namespace pssim_cli
