// `psctl flash FILE.hex`: the image checked, the application asked for its bootloader, then avrdude.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <vector>

#include "board_cmd.hpp"
#include "hex_image.hpp"

namespace psctl {

void flash_cmd(const GlobalOptions& g, const std::string& hex, const std::string& part, const std::string& avrdude) {
    if (g.port.empty()) throw std::invalid_argument("--port is required");
    // the whole file first: a bad image must not cost the board 8 s without control (the bootloader's wait)
    const AppArea area = app_area(part);
    const HexSummary img = check_application_hex(hex, area);
    std::cout << "psctl: " << hex << ": " << img.data_bytes << " bytes for the " << area.mcu << " (application area "
              << area.app_limit << " bytes)\n";
    // The port stays locked while avrdude runs (avrdude opens it on its own, and does not lock it), so
    // that no other psctl talks into the upload. It is not read meanwhile: avrdude gets every byte.
    std::unique_ptr<Device> d;
    std::unique_ptr<SerialPort> held;  // the lock alone, when no application answered
    try {
        d = std::make_unique<Device>(g.port, 1.0, true);  // any protocol: an old firmware is upgraded too
        // a board that names its chip (protocol 2 on) must be the --part chip: refused before the reset
        if (!d->id().mcu.empty() && d->id().mcu != area.mcu)
            throw std::invalid_argument("--part " + part + " is the " + area.mcu + ", but the board on " + g.port +
                                        " is an " + d->id().mcu + " (" + d->firmware() + ")");
        d->command("boot");  // "ok boot": the application resets into the bootloader, which listens 8 s
        std::cout << "psctl: " << d->firmware() << " on " << g.port << " entered its bootloader\n";
    } catch (const LinkError& e) {
        // a board already in its bootloader answers STK500 bytes, or nothing; a busy port is no such case
        if (std::string(e.what()).find("port busy") != std::string::npos) throw;
        std::cout << "psctl: no application answers on " << g.port << " (" << e.what()
                  << "); assuming the bootloader listens\n";
        held = std::make_unique<SerialPort>(g.port);
    }
    if (g_interrupted) throw Interrupted();  // Ctrl-C while asking: no upload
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
    // Ctrl-C reaches avrdude too (the same process group); a SIGTERM to psctl alone is passed on. An
    // upload stopped half-way leaves the board in psboot, which starts no application until an upload
    // completes (docs/bootloader.md).
    int status = 0;
    bool passed_on = false;
    while (waitpid(pid, &status, 0) < 0) {
        if (g_interrupted && !passed_on) {
            kill(pid, SIGTERM);
            passed_on = true;
        }
    }
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (rc) std::cerr << "psctl: avrdude failed (exit status " << rc << ")\n";
    g_exit_status = rc;
}

}  // namespace psctl
