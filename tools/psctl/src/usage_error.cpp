#include "usage_error.hpp"

namespace psctl {

std::string usage_error_text(const CLI::App& app, const CLI::ParseError& e) {
    if (!dynamic_cast<const CLI::RequiredError*>(&e) || std::string(e.what()).find("subcommand") == std::string::npos)
        return e.what();
    // the deepest command given (`psctl params xyz`: params), and the word that was not one of its commands
    const CLI::App* at = &app;
    std::string path = "psctl";
    for (auto sub = at->get_subcommands(); !sub.empty(); sub = at->get_subcommands()) {
        at = sub.front();
        path += " " + at->get_name();
    }
    std::string known;
    for (const CLI::App* s : at->get_subcommands([](const CLI::App*) { return true; })) known += (known.empty() ? "" : ", ") + s->get_name();
    for (const auto& word : app.remaining(true)) {
        if (!word.empty() && word[0] != '-')
            return "unknown command '" + word + "' for " + path + " (one of: " + known + ")";
    }
    return path + " needs a command: one of " + known;
}

}  // namespace psctl
