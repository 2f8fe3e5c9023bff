#include "key_input.hpp"

#include <poll.h>
#include <unistd.h>

#include <csignal>

namespace pssim_cli {

namespace {
// A background process that reads its terminal is stopped (SIGTTIN): `pssim --pty ... &` reads no keys.
bool background_on_tty() { return isatty(STDIN_FILENO) && tcgetpgrp(STDIN_FILENO) != getpgrp(); }
}  // namespace

KeyInput::KeyInput(pssim::Board& board) : board_(board) {
    if (isatty(STDIN_FILENO) && !background_on_tty() && tcgetattr(STDIN_FILENO, &saved_) == 0) {
        termios raw = saved_;
        raw.c_lflag &= tcflag_t(~(ICANON | ECHO));
        raw.c_cc[VMIN] = 0;
        raw.c_cc[VTIME] = 0;
        raw_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
    }
}

KeyInput::~KeyInput() {
    if (!raw_) return;
    auto* old = std::signal(SIGTTOU, SIG_IGN);  // restored even if pssim was moved to the background
    tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
    std::signal(SIGTTOU, old);
}

void KeyInput::poll() {
    const double now = board_.sim().time();
    while (open_ && !background_on_tty()) {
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
