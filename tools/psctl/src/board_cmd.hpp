// The subcommands that talk to a board (real or pssim's pty): thin commands over the protocol,
// params pull/push, log, step, flash.
#pragma once
#include <CLI/CLI.hpp>
#include <csignal>
#include <string>

namespace psctl {

struct GlobalOptions {
    std::string port;      // --port
    double timeout = 2.0;  // --timeout: seconds to wait for a reply
};

// Set by SIGINT/SIGTERM; long commands leave the board in a defined mode and exit 130.
extern volatile std::sig_atomic_t g_interrupted;
// The exit status a command asks for (0 unless set).
extern int g_exit_status;

void add_board_commands(CLI::App& app, GlobalOptions& g);

}  // namespace psctl
