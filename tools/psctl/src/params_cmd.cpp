// `psctl params pull FILE` and `psctl params push FILE [--save]`.
#include <ctime>
#include <fstream>
#include <iostream>

#include "board_cmd.hpp"
#include "param_file.hpp"

namespace psctl {

using pscontrol::ParamId;

std::vector<ParamEntry> push_order(const std::vector<ParamEntry>& entries) {
    // The firmware's switch to manual copies the present output into m (bumpless), and a switch to auto
    // starts from m: so the mode after the law and the setpoint, and m after the mode when the file
    // says manual (its m is then the output to hold), before it when the file says auto (the switch
    // starts from it).
    const ParamEntry* mode = nullptr;
    const ParamEntry* m = nullptr;
    std::vector<ParamEntry> order;
    for (const auto& e : entries) {
        if (e.id == ParamId::mode) mode = &e;
        else if (e.id == ParamId::m) m = &e;
        else order.push_back(e);
    }
    const bool manual = mode && mode->text == "manual";
    if (m && !manual) order.push_back(*m);
    if (mode) order.push_back(*mode);
    if (m && manual) order.push_back(*m);
    return order;
}

void params_pull(const GlobalOptions& g, const std::string& file) {
    auto d = connect(g);
    const auto now = d->parameters();
    std::vector<std::pair<ParamId, std::string>> values;
    for (uint8_t i = 0; i < pscontrol::kParamCount; ++i) {
        const auto info = pscontrol::param_info(ParamId(i));
        const auto it = now.find(info.name);
        if (it == now.end()) throw LinkError(g.port + ": `get` did not list " + std::string(info.name));
        values.emplace_back(ParamId(i), it->second);
    }
    std::time_t t = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M", std::localtime(&t));
    const std::string header = "# pscontrol parameters from " + g.port + " (" + d->firmware() + "), " + date +
                               "\n# psctl params push FILE sets them, psctl save stores them. name = value  # unit: meaning (range)\n";
    std::ofstream f(file);
    if (!f) throw std::invalid_argument(file + ": cannot write the parameter file");
    f << format_param_file(values, header);
    std::cout << "pulled " << values.size() << " parameters into " << file << "\n";
}

void params_push(const GlobalOptions& g, const std::string& file, bool save) {
    const auto entries = read_param_file(file);  // the whole file first: nothing is sent if a line is bad
    auto d = connect(g);
    const auto before = d->parameters();
    const auto order = push_order(entries);
    std::vector<const ParamEntry*> done;
    auto put_back = [&] {  // what this push changed, newest first
        for (auto it = done.rbegin(); it != done.rend(); ++it) {
            const std::string n = pscontrol::param_info((*it)->id).name;
            d->command("set " + n + " " + before.at(n));
        }
    };
    for (const auto& e : order) {
        const std::string name = pscontrol::param_info(e.id).name;
        try {
            done.push_back(&e);  // before the reply: Ctrl-C while waiting for it puts this one back too
            d->command("set " + name + " " + e.text);
        } catch (const Interrupted&) {
            d->restoring();  // Ctrl-C half-way: the board back to the set it had, not a mix
            put_back();
            throw;
        } catch (const DeviceRefused& r) {
            done.pop_back();
            put_back();
            throw DeviceRefused(file + ":" + std::to_string(e.line) + ": " + name + " = " + e.text + ": " + r.what() +
                                " (the " + std::to_string(done.size()) + " values set before it were restored)");
        }
    }
    int differ = 0;
    for (const auto& e : order) {
        const std::string name = pscontrol::param_info(e.id).name;
        const std::string back = text_param(*d, name.c_str());
        if (back != e.text) {
            std::cerr << "psctl: " << file << ":" << e.line << ": " << name << " reads back as " << back << ", not "
                      << e.text << "\n";
            ++differ;
        }
    }
    std::cout << "pushed " << order.size() << " parameters from " << file << ", " << differ << " differ on read-back\n";
    if (differ) g_exit_status = 1;
    if (save && !differ) std::cout << d->command("save") << "\n";
}

}  // namespace psctl
