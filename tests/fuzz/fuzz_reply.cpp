// psctl's reply decoders (reply_decode.cpp): the `version` reply, `err N`, `ev ...` lines and status's
// reset=N, on arbitrary lines.
// Checks beyond "no crash": a decoder turns a line into names only when the line is one the protocol
// (docs/protocol.md) defines, checked here independently: "ev SEQ SAMPLE KIND ARG" with exactly those four
// numbers (SEQ <= 65535, KIND and ARG <= 255), an error number the protocol has, a reset cause it has;
// anything else comes back as it was.
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "psapp/protocol_codes.hpp"
#include "reply_decode.hpp"

using namespace pscontrol;

namespace {

std::vector<std::string> words(const std::string& s) {
    std::istringstream in(s);
    std::vector<std::string> w;
    for (std::string x; in >> x;) w.push_back(x);
    return w;
}

// decimal digits, at most 9 (the firmware's numbers are <= 32 bits; psctl's limit), value <= max
bool protocol_number(const std::string& s, unsigned long max) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return false;
    return std::stoul(s) <= max;
}

// the error numbers of docs/protocol.md: 1..14 and 16 + each Status but ok
bool defined_error(unsigned long n) {
    return (n >= 1 && n <= unsigned(Err::no_bootloader)) ||
           (n > unsigned(Err::law) && n <= unsigned(Err::law) + unsigned(Status::coefficients_invalid));
}

void check_event(const std::string& line) {
    const std::string out = psctl::event_text(line);
    const auto w = words(line);
    const bool defined = w.size() == 5 && w[0] == "ev" && protocol_number(w[1], 0xFFFF) &&
                         protocol_number(w[2], 0xFFFFFFFFul) && protocol_number(w[3], 0xFF) && protocol_number(w[4], 0xFF);
    if (!defined) {
        FUZZ_CHECK(out == line, "'%s' is no event line, decoded as '%s'", line.c_str(), out.c_str());
        return;
    }
    FUZZ_CHECK(out.rfind("ev seq=" + w[1] + " n=" + w[2] + " ", 0) == 0, "'%s' -> '%s'", line.c_str(), out.c_str());
    const unsigned long kind = std::stoul(w[3]);
    if (kind >= unsigned(EventKind::count))
        FUZZ_CHECK(out.find(" kind-" + w[3]) != std::string::npos, "'%s' -> '%s'", line.c_str(), out.c_str());
    else
        FUZZ_CHECK(out.find(std::string(" ") + event_name(EventKind(kind))) != std::string::npos, "'%s' -> '%s'",
                   line.c_str(), out.c_str());
}

void check_error(const std::string& line) {
    const std::string out = psctl::error_text(line);
    const std::string code = line.size() > 4 ? line.substr(4) : "";
    const bool number = protocol_number(code, 999999999);
    if (number && defined_error(std::stoul(code)))
        FUZZ_CHECK(out == error_name(unsigned(std::stoul(code))), "'%s' -> '%s'", line.c_str(), out.c_str());
    else if (number)
        FUZZ_CHECK(out == "error " + code + " (unknown to this psctl)", "'%s' -> '%s'", line.c_str(), out.c_str());
    else
        FUZZ_CHECK(out == (code.empty() ? "refused" : code), "'%s' -> '%s'", line.c_str(), out.c_str());
}

void check_status(const std::string& line) {
    const std::string out = psctl::status_text(line);
    const size_t at = line.find("reset=");
    if (at == std::string::npos) {
        FUZZ_CHECK(out == line, "'%s' -> '%s'", line.c_str(), out.c_str());
        return;
    }
    const size_t from = at + 6, to = line.find(' ', from);
    const std::string code = line.substr(from, to == std::string::npos ? std::string::npos : to - from);
    static const char* const kCauses[] = {"unknown", "power-on", "external", "brown-out", "watchdog"};
    std::string name;
    if (protocol_number(code, 999999999)) {
        const unsigned long n = std::stoul(code);
        if (n <= 4) name = kCauses[n];
        else if (n == unsigned(EventKind::bootloader)) name = "bootloader";
    }
    const std::string want = name.empty() ? line : line.substr(0, from) + name + (to == std::string::npos ? "" : line.substr(to));
    FUZZ_CHECK(out == want, "'%s' -> '%s', not '%s'", line.c_str(), out.c_str(), want.c_str());
}

void check_version(const std::string& line) {
    psctl::FirmwareId id;
    if (!psctl::parse_firmware_id(line, id)) return;
    const auto w = words(line);
    FUZZ_CHECK(w.size() >= 2 && w[0] == "pscontrol" && id.version == w[1], "'%s' accepted as pscontrol's", line.c_str());
    if (w.size() >= 3)
        FUZZ_CHECK(w[2][0] == 'p' && protocol_number(w[2].substr(1), 999999999) && id.protocol == std::stoi(w[2].substr(1)),
                   "'%s': protocol %d", line.c_str(), id.protocol);
    else
        FUZZ_CHECK(id.protocol == 1 && id.mcu.empty(), "'%s': protocol %d", line.c_str(), id.protocol);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // one reply line (the serial reader splits at '\n')
    std::string line = fuzz_text(data, size);
    line = line.substr(0, line.find('\n'));
    check_event(line);
    check_error(line);
    check_status(line);
    check_version(line);
    return 0;
}
