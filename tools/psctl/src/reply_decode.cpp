#include "reply_decode.hpp"

#include <cstdlib>
#include <sstream>

#include "psapp/protocol_codes.hpp"

namespace psctl {

namespace {
bool number(const std::string& s, unsigned long& v) {  // digits only
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9) return false;
    v = std::strtoul(s.c_str(), nullptr, 10);
    return true;
}
}  // namespace

bool parse_firmware_id(const std::string& reply, FirmwareId& id) {
    std::istringstream s(reply);
    std::string name, p, mcu;
    if (!(s >> name >> id.version) || name != "pscontrol") return false;
    id.protocol = 1;
    id.mcu.clear();
    unsigned long n;
    if (s >> p) {
        if (p.size() < 2 || p[0] != 'p' || !number(p.substr(1), n)) return false;
        id.protocol = int(n);
        s >> id.mcu;
    }
    return true;
}

std::string error_text(const std::string& err_line) {
    const std::string code = err_line.size() > 4 ? err_line.substr(4) : "";
    unsigned long n;
    if (!number(code, n)) return code.empty() ? "refused" : code;
    if (const char* name = pscontrol::error_name(unsigned(n))) return name;
    return "error " + code + " (unknown to this psctl)";
}

std::string event_text(const std::string& ev_line) {
    std::istringstream s(ev_line);
    std::string ev, f[4];
    unsigned long v[4];
    if (!(s >> ev >> f[0] >> f[1] >> f[2] >> f[3]) || ev != "ev" || s >> ev) return ev_line;  // exactly 5 words
    for (int i = 0; i < 4; ++i)
        if (!number(f[i], v[i])) return ev_line;
    if (v[0] > 0xFFFF || v[2] > 0xFF || v[3] > 0xFF) return ev_line;  // seq u16, kind and arg bytes
    const auto kind = pscontrol::EventKind(v[2]);
    const char* name = v[2] < unsigned(pscontrol::EventKind::count) ? pscontrol::event_name(kind) : nullptr;
    std::string out = "ev seq=" + f[0] + " n=" + f[1] + " " + (name ? name : "kind-" + f[2]);
    const char* arg = name ? pscontrol::event_arg_name(kind) : nullptr;
    // bit 7: made on the operator panel (printed last, after the argument without it)
    const bool panel = name && pscontrol::event_has_source(kind) && (v[3] & pscontrol::kEventFromPanel);
    if (panel) {
        v[3] &= ~static_cast<unsigned long>(pscontrol::kEventFromPanel);
        f[3] = std::to_string(v[3]);
    }
    if (arg && std::string(arg) == "param")
        out += " " + std::string(v[3] < pscontrol::kParamCount ? pscontrol::param_info(pscontrol::ParamId(v[3])).name : "?");
    else if (arg)
        out += " " + std::string(arg) + "=" + f[3];
    else if (v[3])
        out += " arg=" + f[3];
    if (panel) out += " source=panel";
    return out;
}

std::string status_text(const std::string& status_reply) {
    const auto at = status_reply.find("reset=");
    if (at == std::string::npos) return status_reply;
    const auto from = at + 6, to = status_reply.find(' ', from);
    const std::string code = status_reply.substr(from, to == std::string::npos ? std::string::npos : to - from);
    unsigned long n;
    const char* name = number(code, n) ? pscontrol::reset_cause_name(unsigned(n)) : nullptr;
    if (!name) return status_reply;
    return status_reply.substr(0, from) + name + (to == std::string::npos ? "" : status_reply.substr(to));
}

}  // namespace psctl
