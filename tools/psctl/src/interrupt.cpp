#include "interrupt.hpp"

namespace psctl {

volatile std::sig_atomic_t g_interrupted = 0;

void install_interrupt_handlers() {
    struct sigaction sa {};
    sa.sa_handler = [](int) { g_interrupted = 1; };
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace psctl
