#include "param_file.hpp"

#include <sys/stat.h>

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace psctl {

using pscontrol::ParamId;

std::string param_text(ParamId id, int32_t raw) {
    char buf[24];
    const uint8_t n = pscontrol::format_param(id, raw, buf);
    return std::string(buf, n);
}

std::vector<ParamEntry> parse_params(const std::string& text, const std::string& origin) {
    std::vector<ParamEntry> out;
    std::vector<std::string> errors;
    std::map<int, int> first_line;  // param -> line
    std::istringstream in(text);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        const std::string where = origin + ":" + std::to_string(n) + ": ";
        const auto hash = line.find('#');
        if (hash != std::string::npos) line.erase(hash);
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos) continue;
        const auto last = line.find_last_not_of(" \t\r");
        line = line.substr(first, last - first + 1);
        const auto eq = line.find('=');
        if (eq == std::string::npos) {
            errors.push_back(where + "expected 'name = value', got '" + line + "'");
            continue;
        }
        auto trim = [](std::string s) {
            const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
            return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
        };
        const std::string name = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
        ParamId id;
        if (name.empty() || !pscontrol::find_param(name.c_str(), id)) {
            errors.push_back(where + "unknown parameter '" + name + "'");
            continue;
        }
        if (value.empty() || value.find_first_of(" \t") != std::string::npos) {
            errors.push_back(where + name + ": expected one value, got '" + value + "'");
            continue;
        }
        int32_t raw = 0;
        const auto r = pscontrol::parse_param(id, value.c_str(), raw);
        if (r != pscontrol::ParseResult::ok) {
            std::string msg = where + name + " = " + value + ": " + pscontrol::parse_result_text(r);
            const auto info = pscontrol::param_info(id);
            if (r == pscontrol::ParseResult::out_of_range)
                msg += " (" + param_text(id, info.min) + " .. " + param_text(id, info.max) + ")";
            errors.push_back(msg);
            continue;
        }
        const auto seen = first_line.find(int(id));
        if (seen != first_line.end()) {
            errors.push_back(where + name + " is given twice (first on line " + std::to_string(seen->second) + ")");
            continue;
        }
        first_line[int(id)] = n;
        out.push_back({id, raw, param_text(id, raw), n});
    }
    if (!errors.empty()) {
        std::string all;
        for (const auto& e : errors) all += (all.empty() ? "" : "\n") + e;
        throw std::invalid_argument(all);
    }
    return out;
}

std::vector<ParamEntry> read_param_file(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        throw std::invalid_argument(path + ": is a directory, not a parameter file");
    std::ifstream f(path);
    if (!f) throw std::invalid_argument(path + ": cannot read the parameter file");
    std::ostringstream s;
    s << f.rdbuf();
    if (f.bad()) throw std::invalid_argument(path + ": cannot read the parameter file");
    auto entries = parse_params(s.str(), path);
    // an empty file is a mistake (a failed pull, the wrong name), not "change nothing, successfully"
    if (entries.empty()) throw std::invalid_argument(path + ": no parameters in the file (empty, or only comments)");
    return entries;
}

std::string format_param_file(const std::vector<std::pair<ParamId, std::string>>& values, const std::string& header) {
    std::ostringstream o;
    o << header;
    for (const auto& [id, text] : values) {
        const auto info = pscontrol::param_info(id);
        std::string line = std::string(info.name) + " = " + text;
        if (line.size() < 18) line.resize(18, ' ');
        const std::string unit = pscontrol::param_unit(id);
        o << line << "  # " << (unit.empty() ? "" : unit + ": ") << pscontrol::param_description(id);
        // the range the firmware accepts (an enumeration's choices are in its description)
        if (info.decimals != pscontrol::kEnumeration)
            o << " (" << param_text(id, info.min) << " .. " << param_text(id, info.max) << ")";
        o << "\n";
    }
    return o.str();
}

}  // namespace psctl
