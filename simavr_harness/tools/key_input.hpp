// pssim --pty: keys typed on the terminal running pssim press the board's buttons, '1'..'4' = S1..S4,
// 0.15 simulated s per key (a tap). On a terminal (the foreground one) input is switched to
// non-canonical, no-echo mode (Ctrl-C still stops pssim) and restored by the destructor; any other
// stdin (a pipe) is read as it comes.
#pragma once
#include <termios.h>

#include "pssim/board.hpp"

namespace pssim_cli {

class KeyInput {
public:
    static constexpr double kPress_s = 0.15;

    explicit KeyInput(pssim::Board& board);
    ~KeyInput();
    KeyInput(const KeyInput&) = delete;
    KeyInput& operator=(const KeyInput&) = delete;

    void poll();  // presses for the keys typed since the last call, releases those due; never blocks

private:
    pssim::Board& board_;
    double release_at_[4] = {-1, -1, -1, -1};
    bool open_ = true;  // stdin not at its end
    bool raw_ = false;
    termios saved_{};
};

}  // namespace pssim_cli
