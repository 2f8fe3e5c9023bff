// `psctl flash FILE.hex`: the application asked for its bootloader, then avrdude.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

#include "board_cmd.hpp"

namespace psctl {

void flash_cmd(const GlobalOptions& g, const std::string& hex, const std::string& part, const std::string& avrdude) {
    if (g.port.empty()) throw std::invalid_argument("--port is required");
    if (!std::ifstream(hex)) throw std::invalid_argument(hex + ": cannot read the image");
    try {
        Device d(g.port, 1.0);
        d.command("boot");  // "ok boot": the application resets into the bootloader, which listens 8 s
        std::cout << "psctl: " << d.firmware() << " on " << g.port << " entered its bootloader\n";
    } catch (const LinkError& e) {
        std::cout << "psctl: no application answers on " << g.port << " (" << e.what()
                  << "); assuming the bootloader listens\n";
    }
    std::vector<std::string> args = {avrdude, "-c", "arduino", "-p", part, "-P", g.port, "-b", "38400",
                                      "-U", "flash:w:" + hex + ":i"};
    std::cout << "psctl:";
    for (const auto& a : args) std::cout << " " << a;
    std::cout << std::endl;
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("cannot start avrdude");
    if (pid == 0) {
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execvp(argv[0], argv.data());
        std::perror(("psctl: " + avrdude).c_str());
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
    }
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (rc) std::cerr << "psctl: avrdude failed (exit status " << rc << ")\n";
    g_exit_status = rc;
}

}  // namespace psctl
