// The subcommands that talk to a board (real or pssim's pty), one file each: the thin protocol commands
// (board_cmd.cpp), params pull/push (params_cmd.cpp), log and step (capture_cmd.cpp), flash (flash_cmd.cpp).
#pragma once
#include <CLI/CLI.hpp>
#include <csignal>
#include <memory>
#include <string>
#include <vector>

#include "device.hpp"
#include "interrupt.hpp"
#include "param_file.hpp"

namespace psctl {

struct GlobalOptions {
    std::string port;      // --port
    double timeout = 2.0;  // --timeout: seconds to wait for a reply
};

// The exit status a command asks for (0 unless set).
extern int g_exit_status;

void add_board_commands(CLI::App& app, GlobalOptions& g);

// for the command files
std::unique_ptr<Device> connect(const GlobalOptions& g);  // --port required; checks the firmware answers
std::string text_param(Device& d, const char* name);      // "0.110" for `get tv`
double number_param(Device& d, const char* name);       // 0.11 for `get tv`
void params_pull(const GlobalOptions& g, const std::string& file);
void params_push(const GlobalOptions& g, const std::string& file, bool save);
// The order push sets a file's entries in (the mode and m so that both read back as written).
std::vector<ParamEntry> push_order(const std::vector<ParamEntry>& entries);
void log_cmd(const GlobalOptions& g, double duration, const std::string& csv, const std::string& plot, int every);
struct StepOptions {
    double from = 0, to = 0, duration = 0, settle = 2.0, pre = -1;
    std::string csv, plot;
};
void step_cmd(const GlobalOptions& g, const StepOptions& o);
void flash_cmd(const GlobalOptions& g, const std::string& hex, const std::string& part, const std::string& avrdude);

}  // namespace psctl
