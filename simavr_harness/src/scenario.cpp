#include "pssim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "pssim/simulator.hpp"

namespace pssim {

namespace {

double parse_number(const std::string& s, const std::string& where, const char* what) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) throw InputError(where + ": " + what + " '" + s + "' is not a number");
    return v;
}

constexpr double kDefaultPress_s = 0.1;

// A whole number 0..max (an ADC channel, a button), checked before it is made an int (tests/fuzz found
// that "1e300" made int() undefined); the message says the range.
int small_number(const std::string& s, const std::string& where, const char* what, int max, const std::string& range) {
    const double v = parse_number(s, where, what);
    if (!(v >= 0 && v <= max) || v != std::floor(v) || s.find('.') != std::string::npos) throw InputError(where + ": " + range);
    return int(v);
}

// S1..S4 -> 0..3
int button_number(const std::string& name, const std::string& where) {
    if (name.size() == 2 && name[0] == 'S' && name[1] >= '1' && name[1] <= '4') return name[1] - '1';
    throw InputError(where + ": button '" + name + "' is not one of S1..S4");
}

// fig12 (Chamraz Fig. 12): K_R = 1, T_I = 0.5 s, T_v = 0.11 s, eps = 1; 0 -> 3 V, then 3 -> 1 V.
const char* const kFig12 =
    "0.02 uart log on\n"
    "0.02 uart set algo ps\n"
    "0.02 uart set kr 1\n"
    "0.02 uart set ti 0.5\n"
    "0.02 uart set tv 0.11\n"
    "0.02 uart set eps 1\n"
    "0.02 uart mode auto\n"
    "0.5 uart set w 3\n"
    "5.0 uart set w 1\n"
    "9.5 end\n";

// fig13 (Chamraz Fig. 13): setpoint 3 V, the 20 kOhm load at 3 s, removed at 6 s, with the paper's
// disturbance settings K_R = 3, T_v = 0.037 s (compare K_R = 1, T_v = 0.11 s with --set).
const char* const kFig13 =
    "0.02 uart log on\n"
    "0.02 uart set algo ps\n"
    "0.02 uart set kr 3\n"
    "0.02 uart set ti 0.5\n"
    "0.02 uart set tv 0.037\n"
    "0.02 uart set eps 1\n"
    "0.02 uart mode auto\n"
    "0.1 uart set w 3\n"
    "3.0 load on 20000\n"
    "6.0 load off\n"
    "9.0 end\n";

}  // namespace

double Scenario::end_time() const {
    for (const auto& e : events)
        if (e.kind == Event::Kind::end) return e.t;
    return events.empty() ? 1.0 : events.back().t + 1.0;
}

Scenario parse_scenario_text(const std::string& text, const std::string& origin) {
    Scenario sc;
    sc.name = origin;
    std::istringstream in(text);
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        const std::string where = origin + ":" + std::to_string(n);
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;  // blank or comment
        std::istringstream ls(line);
        std::string ts, cmd;
        if (!(ls >> ts)) continue;  // blank
        if (!(ls >> cmd)) throw InputError(where + ": a time needs a command after it");
        Event e;
        e.where = where;
        e.t = parse_number(ts, where, "time");
        if (e.t < 0) throw InputError(where + ": negative time");
        std::vector<std::string> args;
        for (std::string a; ls >> a;) args.push_back(a);
        auto need = [&](size_t lo, size_t hi) {
            if (args.size() < lo || args.size() > hi)
                throw InputError(where + ": '" + cmd + "' takes " + std::to_string(lo) +
                                 (hi != lo ? ".." + std::to_string(hi) : "") + " argument(s)");
        };
        if (cmd == "uart") {
            const auto pos = line.find("uart");
            std::string rest = line.substr(pos + 4);
            rest.erase(0, rest.find_first_not_of(" \t"));
            while (!rest.empty() && (rest.back() == '\r' || rest.back() == ' ')) rest.pop_back();
            if (rest.empty()) throw InputError(where + ": 'uart' needs the text to send");
            e.kind = Event::Kind::uart;
            e.text = rest;
        } else if (cmd == "load") {
            need(1, 2);
            if (args[0] == "on") {
                e.kind = Event::Kind::load_on;
                e.value = args.size() > 1 ? parse_number(args[1], where, "resistance") : 20000.0;
                if (!(e.value > 0)) throw InputError(where + ": the load resistance must be positive");
            } else if (args[0] == "off" && args.size() == 1) {
                e.kind = Event::Kind::load_off;
            } else {
                throw InputError(where + ": 'load' takes 'on [ohms]' or 'off'");
            }
        } else if (cmd == "adc") {
            need(2, 2);
            e.kind = Event::Kind::adc;
            e.channel = small_number(args[0], where, "channel", 7, "ADC channel must be 0..7");
            e.value = parse_number(args[1], where, "voltage");
            if (e.value < 0 || e.value > 5.5) throw InputError(where + ": voltage must be 0..5.5 V");
        } else if (cmd == "button") {
            need(2, 2);
            e.channel = small_number(args[0], where, "button", 3, "button must be 0..3");
            if (args[1] == "press") e.kind = Event::Kind::button_press;
            else if (args[1] == "release") e.kind = Event::Kind::button_release;
            else throw InputError(where + ": 'button N' takes 'press' or 'release'");
        } else if (cmd == "press" || cmd == "hold") {
            // two events: the press at t, the release `duration` later
            if (args.empty() || args.size() > 2 || (cmd == "hold" && args.size() != 2))
                throw InputError(where + ": '" + cmd + "' takes a button S1..S4 and " +
                                 (cmd == "hold" ? "a duration in s" : "an optional duration in s (default 0.1)"));
            e.channel = button_number(args[0], where);
            const double dur = args.size() > 1 ? parse_number(args[1], where, "duration") : kDefaultPress_s;
            if (!(dur > 0)) throw InputError(where + ": the duration must be positive");
            e.kind = Event::Kind::button_press;
            sc.events.push_back(e);
            e.kind = Event::Kind::button_release;
            e.t += dur;
            if (!std::isfinite(e.t)) throw InputError(where + ": the release time is not a number");  // 1e308 + 1e308
        } else if (cmd == "perturb") {
            // "-5C", "-0.5V" or "-5 C": the amount and its unit
            need(1, 2);
            std::string amount = args[0] + (args.size() > 1 ? args[1] : "");
            const char unit = amount.empty() ? 0 : amount.back();
            if (unit != 'C' && unit != 'V')
                throw InputError(where + ": 'perturb' takes an output step with its unit, e.g. -5C or -0.5V");
            amount.pop_back();
            e.kind = Event::Kind::perturb;
            e.value = parse_number(amount, where, "perturbation");
            e.text = std::string(1, unit);
        } else if (cmd == "power-cycle") {
            need(0, 0);
            e.kind = Event::Kind::power_cycle;
        } else if (cmd == "reset") {
            need(0, 0);
            e.kind = Event::Kind::reset;
        } else if (cmd == "end") {
            need(0, 0);
            e.kind = Event::Kind::end;
        } else {
            throw InputError(where + ": unknown command '" + cmd +
                             "' (uart, load, adc, button, press, hold, perturb, power-cycle, reset, end)");
        }
        sc.events.push_back(e);
    }
    std::stable_sort(sc.events.begin(), sc.events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
    return sc;
}

Scenario parse_scenario_file(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw InputError(path + ": cannot open the scenario");
    std::stringstream ss;
    ss << f.rdbuf();
    return parse_scenario_text(ss.str(), path);
}

std::vector<std::string> preset_names() { return {"fig12", "fig13"}; }
bool is_preset(const std::string& name) { return name == "fig12" || name == "fig13"; }

Scenario preset_scenario(const std::string& name) {
    if (name == "fig12") return parse_scenario_text(kFig12, "preset fig12");
    if (name == "fig13") return parse_scenario_text(kFig13, "preset fig13");
    throw InputError("unknown scenario preset '" + name + "' (fig12, fig13, or a file)");
}

}  // namespace pssim
