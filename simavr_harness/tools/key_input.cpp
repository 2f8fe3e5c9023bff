#include "key_input.hpp"

#include <poll.h>
#include <unistd.h>

namespace pssim_cli {

KeyInput::KeyInput(pssim::Board& board) : board_(board) {
    // only the foreground process may change the terminal (a background one would be stopped)
    if (isatty(STDIN_FILENO) && tcgetpgrp(STDIN_FILENO) == getpgrp() && tcgetattr(STDIN_FILENO, &saved_) == 0) {
        termios raw = saved_;
        raw.c_lflag &= tcflag_t(~(ICANON | ECHO));
        raw.c_cc[VMIN] = 0;
        raw.c_cc[VTIME] = 0;
        raw_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
    }
}

KeyInput::~KeyInput() {
    if (raw_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
}

void KeyInput::poll() {
    const double now = board_.sim().time();
    while (open_) {
        pollfd p{STDIN_FILENO, POLLIN, 0};
        if (::poll(&p, 1, 0) <= 0 || !(p.revents & (POLLIN | POLLHUP))) break;
        char buf[64];
        const ssize_t n = ::read(STDIN_FILENO, buf, sizeof buf);
        if (n <= 0) {
            open_ = raw_;  // a pipe at its end stays so; a terminal can be typed on again
            break;
        }
        for (ssize_t i = 0; i < n; ++i)
            if (buf[i] >= '1' && buf[i] <= '4') {
                const int b = buf[i] - '1';
                board_.set_button(b, true);
                release_at_[b] = now + kPress_s;
            }
    }
    for (int b = 0; b < 4; ++b)
        if (release_at_[b] >= 0 && now >= release_at_[b]) {
            board_.set_button(b, false);
            release_at_[b] = -1;
        }
}

}  // namespace pssim_cli
