#include "device.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "psapp/protocol_codes.hpp"
#include "reply_decode.hpp"

namespace psctl {

bool parse_data_line(const std::string& line, DataLine& d) {
    if (line.rfind("n:", 0) != 0) return false;
    std::istringstream s(line);
    std::string field;
    int seen = 0;
    while (std::getline(s, field, ',')) {
        const auto colon = field.find(':');
        if (colon == std::string::npos) return false;
        const std::string k = field.substr(0, colon);
        char* end = nullptr;
        const double v = std::strtod(field.c_str() + colon + 1, &end);
        if (end == field.c_str() + colon + 1 || *end) return false;
        if (k == "n") d.n = long(v);
        else if (k == "w") d.w_V = v / 1000;
        else if (k == "y") d.y_V = v / 1000;
        else if (k == "m") d.m_V = v / 1000;
        else if (k == "e") d.e_V = v / 1000;
        else if (k == "mode") d.mode = int(v);
        else if (k == "sat") d.sat = int(v);
        else continue;
        ++seen;
    }
    return seen >= 4;
}

namespace {
bool is_greeting(const std::string& l) {
    return l.rfind("ok pscontrol ", 0) == 0 && l.size() > 6 && l.compare(l.size() - 6, 6, " ready") == 0;
}
std::string printable(const std::string& s) {
    std::string out;
    char b[5];
    for (unsigned char c : s.substr(0, 24)) {
        if (c >= 0x20 && c < 0x7F) out += char(c);
        else std::snprintf(b, sizeof b, "\\x%02X", c), out += b;
    }
    return out;
}
std::string seconds_text(double s) {  // "2", "0.5"
    char b[32];
    std::snprintf(b, sizeof b, "%g", s);
    return b;
}
}  // namespace

Device::Device(const std::string& port, double timeout_s, bool any_protocol) : port_(port), timeout_s_(timeout_s) {
    // A line may be half-typed on the device (a terminal before us): an empty line ends it, unanswered.
    port_.write("\n", timeout_s_);
    firmware_ = command("version");
    if (!parse_firmware_id(firmware_, id_))
        throw LinkError(port + ": answers something else ('ok " + firmware_ + "' to version): not the pscontrol firmware");
    if (id_.protocol != pscontrol::kProtocolVersion && !any_protocol)
        throw LinkError(port + ": " + firmware_ + " speaks protocol p" + std::to_string(id_.protocol) +
                        ", this psctl knows only p" + std::to_string(pscontrol::kProtocolVersion) +
                        " (upload a matching firmware with psctl flash, or use the psctl of that firmware)");
}

bool Device::pump(double timeout_s) {
    const auto l = port_.read_line(timeout_s);
    if (!l) return false;
    DataLine d;
    if (sink_ && parse_data_line(*l, d)) sink_(d);
    return true;
}

std::string Device::reply_line(const std::string& what, std::vector<std::string>* event_lines) {
    std::string others;
    bool data = false;
    // one deadline for the reply, however many other lines arrive before it (a chattering device)
    const auto deadline = deadline_in(timeout_s_);
    for (;;) {
        const auto l = port_.read_line(deadline);
        if (!l) {
            const std::string stray = !others.empty() ? others : port_.stray();
            if (stray.empty() && data)
                throw LinkError(port_.path() + ": no reply to '" + what + "' within " + seconds_text(timeout_s_) +
                                " s, only data lines (the command lost on the line?)");
            if (stray.empty())
                throw LinkError(port_.path() + ": no answer to '" + what + "' within " +
                                seconds_text(timeout_s_) + " s (is a pscontrol board connected, at 38400 baud?)");
            throw LinkError(port_.path() + ": answers something else to '" + what + "': '" + printable(stray) +
                            "' (not the pscontrol firmware; a board in its bootloader starts the application after 8 s)");
        }
        if (l->rfind("ok", 0) == 0 && (l->size() == 2 || (*l)[2] == ' ') && !is_greeting(*l)) return *l;
        if (l->rfind("err", 0) == 0 && (l->size() == 3 || (*l)[3] == ' ')) return *l;
        DataLine d;
        if (parse_data_line(*l, d)) {
            data = true;
            if (sink_) sink_(d);
        } else if (l->rfind("ev ", 0) == 0) {
            if (event_lines) event_lines->push_back(*l);
        } else if (!is_greeting(*l) && others.empty()) {
            others = *l;
        }
    }
}

std::string Device::command(const std::string& line, std::vector<std::string>* event_lines) {
    if (reply_owed_) resync();
    port_.write(line + "\n", timeout_s_);
    reply_owed_ = true;  // until its reply is read (a timeout or Ctrl-C leaves it owed)
    const std::string r = reply_line(line, event_lines);
    reply_owed_ = false;
    if (r.rfind("err", 0) == 0) throw DeviceRefused("'" + line + "': " + error_text(r));
    return r.size() > 3 ? r.substr(3) : "";
}

void Device::resync() {
    // The reply to an earlier command did not come in time (a timeout, Ctrl-C): it may still come, and must
    // not be taken for the next command's (an `err` would then be pinned on the wrong command, and the
    // last reply left over). `version`'s reply is unlike any other: read up to it, dropping the rest.
    port_.write("version\n", timeout_s_);
    for (int dropped = 0; dropped < 4; ++dropped)
        if (reply_line("version").rfind("ok pscontrol", 0) == 0) {
            reply_owed_ = false;
            return;
        }
    throw LinkError(port_.path() + ": replies out of step (more than 3 replies nobody asked for before 'version')");
}

std::vector<std::string> Device::events() {
    // protocol 3: the `ev` lines, oldest first, then "ok events=N", N counting the lines of the same walk
    std::vector<std::string> lines;
    const std::string r = command("events", &lines);  // "events=N"
    const auto eq = r.find('=');
    if (r.rfind("events=", 0) != 0 || eq == std::string::npos)
        throw LinkError(port_.path() + ": answers something else to 'events': 'ok " + r + "'");
    const int n = std::atoi(r.c_str() + eq + 1);
    if (n != int(lines.size()))
        throw LinkError(port_.path() + ": the event list has " + std::to_string(lines.size()) + " lines, its count says " +
                        std::to_string(n) + " (lines lost on the serial line?)");
    std::vector<std::string> out;
    for (const std::string& l : lines) out.push_back(event_text(l));
    return out;
}

std::map<std::string, std::string> Device::parameters() {
    std::map<std::string, std::string> out;
    std::istringstream s(command("get"));
    for (std::string kv; s >> kv;) {
        const auto eq = kv.find('=');
        if (eq != std::string::npos) out[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    return out;
}

}  // namespace psctl
