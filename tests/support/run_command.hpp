// Runs a command line, returning its exit status and what it printed (stderr too, unless told not to).
#pragma once
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace testsupport {

struct CommandResult {
    int status;
    std::string out;
};

inline CommandResult run_command(const std::string& command_line, bool with_stderr = true) {
    const std::string cmd = command_line + (with_stderr ? " 2>&1" : " 2>/dev/null");
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return {-1, ""};
    std::string out;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int st = pclose(p);
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

}  // namespace testsupport
