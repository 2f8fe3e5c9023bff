// Ctrl-C and SIGTERM: a flag that the waits on the port look at, so that a long command stops where it
// is, leaves the board in a defined mode (log off, the mode restored) and exits 130.
#pragma once
#include <csignal>
#include <stdexcept>

namespace psctl {

// Set by SIGINT/SIGTERM.
extern volatile std::sig_atomic_t g_interrupted;

// Thrown by a wait on the port once the flag is set (unless the port is restoring the board): exit 130.
class Interrupted : public std::runtime_error {
public:
    Interrupted() : std::runtime_error("interrupted") {}
};

// SIGINT and SIGTERM set the flag; no SA_RESTART, so that a blocked wait returns at once.
void install_interrupt_handlers();

}  // namespace psctl
