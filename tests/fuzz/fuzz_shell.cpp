// The firmware's command shell (avr/app/shell.cpp, built for the host against shell_host/'s stand-ins for
// the chip and the other modules) fed arbitrary bytes as received on the UART, a line at a time.
// Checks beyond "no crash", each line against a reference written from docs/protocol.md: a line with a
// fault (longer than 64 characters, a character outside printable ASCII, lost bytes) gets exactly its
// "err N"; a blank line gets nothing; any other line gets exactly one reply, the one the reference
// gives (unknown command, argument counts, unknown parameter, parse errors, the ok texts), never cut by a
// data line; the parameters change only by an accepted `set`/`mode`, `defaults` or `load`, and stay in
// range; the shell always comes back to idle.
#include <cstring>
#include <string>
#include <vector>

#include <avr/io.h>  // shell_host/avr/io.h: the flags (GPIOR0) and the job (GPIOR2)

#include "../../avr/app/shell.hpp"
#include "../../avr/app/version.hpp"  // the ident `version` prints (the host build is the ATmega88's)
#include "fuzz_check.hpp"
#include "psapp/protocol_codes.hpp"
#include "shell_host/shell_stubs.hpp"

using namespace pscontrol;
using shell_host::world;

namespace {

constexpr unsigned kInputMax = 64;

bool idle() { return world().rx.empty() && GPIOR2 == 0 && !(GPIOR0 & (1 << 3)) && !world().saving; }

void run_to_idle() {
    for (int pass = 0; pass < 100; ++pass) {
        shell_service();
        if (idle()) return;
    }
    FUZZ_CHECK(false, "the shell is not idle after 100 passes");
}

void feed(const std::string& bytes) {
    world().rx.insert(world().rx.end(), bytes.begin(), bytes.end());
    run_to_idle();
}

std::string value_text(ParamId id, int32_t raw) {
    char buf[16];
    format_param(id, raw, buf);
    return buf;
}
std::string all_params(const ParamSet& p) {
    std::string s = "ok";
    for (uint8_t i = 0; i < kParamCount; ++i)
        s += std::string(" ") + param_name(ParamId(i)) + "=" + value_text(ParamId(i), p.get(ParamId(i)));
    return s;
}
std::string err(unsigned n) { return "err " + std::to_string(n); }

// The reply the protocol gives to a fault-free line of `words` (1..4 of them), and the parameters after it.
std::vector<std::string> reference(const std::vector<std::string>& w, ParamSet& p) {
    static const char* const kCmds[] = {"get", "set", "mode", "status", "save", "load", "defaults", "events", "log", "version", "boot"};
    static const unsigned kLeast[] = {0, 2, 1, 0, 0, 0, 0, 0, 1, 0, 0}, kMost[] = {1, 2, 1, 0, 0, 0, 0, 0, 2, 0, 0};
    unsigned cmd = 0;
    while (cmd < 11 && w[0] != kCmds[cmd]) ++cmd;
    const unsigned given = unsigned(w.size()) - 1;
    if (cmd == 11) return {err(unsigned(Err::unknown_command))};
    if (given < kLeast[cmd]) return {err(unsigned(Err::missing_argument))};
    if (given > kMost[cmd]) return {err(unsigned(Err::too_many_arguments))};
    ParamId id = ParamId::mode;
    if (cmd <= 1 && given >= 1) {
        uint8_t i = 0;
        while (i < kParamCount && w[1] != param_name(ParamId(i))) ++i;
        if (i == kParamCount) return {err(unsigned(Err::unknown_parameter))};
        id = ParamId(i);
    }
    switch (cmd) {
        case 0: return {given ? "ok " + w[1] + "=" + value_text(id, p.get(id)) : all_params(p)};
        case 1:
        case 2: {
            int32_t raw;
            const ParseResult r = parse_param(id, w[cmd == 1 ? 2 : 1].c_str(), raw);
            if (r != ParseResult::ok) return {err(unsigned(r))};
            p.set(id, raw);
            return {std::string("ok ") + param_name(id) + "=" + value_text(id, raw)};
        }
        case 3: return {"ok mode="};  // (the numbers are the stand-ins')
        case 4: return {"ok saved slot=0 seq=" + std::to_string(world().save_seq + 1)};
        case 5:
            if (!world().have_record) return {err(unsigned(Err::no_record))};
            p = world().saved;
            return {"ok loaded slot=0 seq=" + std::to_string(world().save_seq)};
        case 6: default_params(p); return {"ok defaults"};
        case 7: return {"ev 1 0 1 0", "ev 2 77 8 0", "ok events=2"};  // protocol 3: the count last
        case 8: {
            const std::string words[] = {"off", "on", "every"};
            unsigned k = 0;
            while (k < 3 && w[1] != words[k]) ++k;
            if (k == 3 || (given == 2) != (k == 2)) return {err(unsigned(Err::unknown_choice))};
            uint32_t n = k;
            if (given == 2) {
                n = parse_decimal(w[2].c_str(), 0);
                if (not_a_number(n)) return {err(unsigned(Err::bad_number))};
                if (n > 10000) return {err(unsigned(Err::out_of_range))};
            }
            return {"ok log every=" + std::to_string(n)};
        }
        case 9: return {"ok " PSCONTROL_IDENT};
        default: return {err(unsigned(Err::no_bootloader))};
    }
}

void check_line(const std::string& body, bool terminated) {
    // the receiver's rules (shell.cpp receive()): the fault of the line, the characters it keeps
    unsigned fault = 0, len = 0;
    std::string kept;
    for (char c : body) {
        if (c == 0) fault = unsigned(Err::input_lost);  // kUartLost: a lost byte wins
        else if (len >= kInputMax) fault = fault ? fault : unsigned(Err::line_too_long);
        else {
            if ((uint8_t(c) < 0x20 || uint8_t(c) > 0x7E) && !fault) fault = unsigned(Err::bad_character);
            kept += c;
            ++len;
        }
    }
    std::vector<std::string> words;
    for (size_t i = 0; i < kept.size() && words.size() < 4;) {
        if (kept[i] == ' ') { ++i; continue; }
        const size_t j = kept.find(' ', i);
        words.push_back(kept.substr(i, j == std::string::npos ? j : j - i));
        i = j == std::string::npos ? kept.size() : j;
    }
    ParamSet p = world().params;
    const ParamSet before = p;
    std::vector<std::string> want;
    if (terminated && fault) want = {err(fault)};
    else if (terminated && !words.empty()) want = reference(words, p);

    const size_t from = world().tx.size();
    feed(body + (terminated ? "\n" : ""));
    const std::string out = world().tx.substr(from);
    std::vector<std::string> got;
    for (size_t i = 0; i < out.size();) {
        const size_t e = out.find("\r\n", i);
        FUZZ_CHECK(e != std::string::npos, "output not ended by CR LF: '%s'", out.c_str() + i);
        const std::string line = out.substr(i, e - i);
        i = e + 2;
        if (line.rfind("n:", 0) == 0) {
            FUZZ_CHECK(line.rfind("n:1234,w:", 0) == 0, "a data line '%s'", line.c_str());
            continue;
        }
        got.push_back(line);
    }
    FUZZ_CHECK(got.size() == want.size(), "'%s': %zu reply lines, the reference %zu (first '%s')", kept.c_str(),
               got.size(), want.size(), got.empty() ? "" : got[0].c_str());
    for (size_t i = 0; i < got.size(); ++i) {
        const bool prefix = want[i] == "ok mode=";
        FUZZ_CHECK(prefix ? got[i].rfind(want[i], 0) == 0 : got[i] == want[i], "'%s': '%s', the reference '%s'",
                   kept.c_str(), got[i].c_str(), want[i].c_str());
    }
    FUZZ_CHECK(std::memcmp(&p, &world().params, sizeof p) == 0, "'%s': the parameters are not the reference's",
               kept.c_str());
    FUZZ_CHECK(params_in_range(world().params), "'%s': a parameter out of range", kept.c_str());
    (void)before;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // The shell's state lives in shell.cpp (g_shell): an input ends any line the last one left open and
    // turns logging off, so that every input starts from the same idle shell.
    shell_host::reset_world();
    feed("\nlog off\n");
    world().tx.clear();
    const std::string in(reinterpret_cast<const char*>(data), size);
    for (size_t i = 0; i < in.size();) {
        const size_t e = in.find_first_of("\r\n", i);
        if (e == std::string::npos) {
            check_line(in.substr(i), false);
            break;
        }
        check_line(in.substr(i, e - i), true);
        i = e + 1;
    }
    return 0;
}
