// psctl: the host CLI for pscontrol boards (real or simulated). Exit status: 0 ok; 1 the device refused
// (its reason printed), or a push read back differently; 2 bad input (usage, files); 3 no usable link
// (missing or busy port, no answer, not the pscontrol firmware, samples lost); 130 interrupted (Ctrl-C or
// SIGTERM; the board left in its mode).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "board_cmd.hpp"
#include "cli_checks.hpp"
#include "design_cmd.hpp"
#include "device.hpp"
#include "eeprom_image_cmd.hpp"
#include "interrupt.hpp"
#include "tune_cmd.hpp"
#include "usage_error.hpp"

int main(int argc, char** argv) {
    CLI::App app{"psctl - design, tune and talk to a pscontrol board"};
    app.require_subcommand(1);
    app.fallthrough();  // `psctl status --port P` as well as `psctl --port P status`
    psctl::GlobalOptions g;
    app.add_option("--port", g.port, "serial port of the board (/dev/ttyUSB0), or pssim's --pty path");
    app.add_option("--timeout", g.timeout, "seconds to wait for a reply")->capture_default_str()->check(psctl::positive());
    psctl::add_design_commands(app);
    psctl::add_board_commands(app, g);
    psctl::add_tune_command(app);
    psctl::add_eeprom_image_command(app);
    psctl::install_interrupt_handlers();
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);  // --help
    } catch (const CLI::ParseError& e) {
        std::cerr << "psctl: " << psctl::usage_error_text(app, e) << "\n(psctl --help, or psctl COMMAND --help)\n";
        return 2;
    } catch (const psctl::Interrupted&) {
        std::cerr << "psctl: interrupted\n";
        return 130;
    } catch (const psctl::DeviceRefused& e) {
        std::cerr << "psctl: the device refused: " << e.what() << "\n";
        return 1;
    } catch (const psctl::LinkError& e) {
        std::cerr << "psctl: " << e.what() << "\n";
        return psctl::g_interrupted ? 130 : 3;
    } catch (const std::exception& e) {
        std::cerr << "psctl: " << e.what() << "\n";
        return 2;
    }
    return psctl::g_interrupted ? 130 : psctl::g_exit_status;
}
