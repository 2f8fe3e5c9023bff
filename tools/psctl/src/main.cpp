// psctl: the host CLI for pscontrol boards (real or simulated).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "design_cmd.hpp"

int main(int argc, char** argv) {
    CLI::App app{"psctl - design, tune and talk to a pscontrol board"};
    app.require_subcommand(1);
    psctl::add_design_commands(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const std::exception& e) {
        std::cerr << "psctl: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
