#include "soak_commands.hpp"

#include <cstring>

#include "pscontrol/controller.hpp"

using namespace pscontrol;

namespace pssoak {

int32_t draw(Rng& r, int32_t lo, int32_t hi) {
    const uint64_t span = uint64_t(int64_t(hi) - int64_t(lo)) + 1;
    return int32_t(int64_t(lo) + int64_t(((uint64_t(r()) << 32) | r()) % span));
}

bool chance(Rng& r, double p) { return r() < p * 4294967296.0; }

std::string value_text(ParamId id, int32_t raw) {
    char buf[16];
    format_param(id, raw, buf);
    return buf;
}

std::string get_reply(const ParamSet& p) {
    std::string s = "ok";
    for (uint8_t i = 0; i < kParamCount; ++i)
        s += std::string(" ") + param_name(ParamId(i)) + "=" + value_text(ParamId(i), p.v[i]);
    return s;
}

namespace {

// A raw value in the parameter's range: often its ends and small values, otherwise uniform (a uniform
// draw over 0..1000 s alone would almost never try what the laws refuse).
int32_t random_raw(Rng& r, ParamId id) {
    const int32_t lo = param_min(id), hi = param_max(id);
    switch (draw(r, 0, 5)) {
        case 0: return lo;
        case 1: return hi;
        case 2: return draw(r, lo, lo + (hi - lo) / 1000);
        case 3: return draw(r, lo, lo + (hi - lo) / 20);
        default: return draw(r, lo, hi);
    }
}

// Another spelling the parser accepts for a decimal: trailing zeros dropped, or a leading zero added.
std::string spelling(Rng& r, ParamId id, int32_t raw) {
    std::string t = value_text(id, raw);
    if (param_is_enum(id)) return t;
    if (chance(r, 0.3)) {
        while (t.back() == '0') t.pop_back();
        if (t.back() == '.') t.pop_back();
    } else if (chance(r, 0.1)) {
        t = "0" + t;
    }
    int32_t back = 0;  // the table's parser is the judge: only what it reads as raw is sent as valid
    if (parse_param(id, t.c_str(), back) != ParseResult::ok || back != raw) t = value_text(id, raw);
    return t;
}

ParamId random_param(Rng& r) { return ParamId(draw(r, 0, kParamCount - 1)); }

}  // namespace

Command set_command(ParamId id, int32_t raw, const std::string& text) {
    Command c;
    c.kind = Command::set;
    c.id = id;
    c.raw = raw;
    c.line = std::string("set ") + param_name(id) + " " + text;
    return c;
}

Command random_set(Rng& r) {
    const ParamId id = random_param(r);
    const int32_t raw = random_raw(r, id);
    return set_command(id, raw, spelling(r, id, raw));
}

Command random_valid(Rng& r) {
    Command c;
    switch (draw(r, 0, 19)) {
        case 0: case 1: case 2: case 3: case 4: case 5: case 6: case 7: return random_set(r);
        case 8: c.kind = Command::get_all; c.line = "get"; break;
        case 9: case 10:
            c.kind = Command::get_one;
            c.id = random_param(r);
            c.line = std::string("get ") + param_name(c.id);
            break;
        case 11: case 12: c.kind = Command::status; c.line = "status"; break;
        case 13: c.kind = Command::version; c.line = "version"; break;
        case 14: c.kind = Command::events; c.line = "events"; break;
        case 15: {
            c.kind = Command::log;
            const int w = draw(r, 0, 2);
            const int n = w == 2 ? (chance(r, 0.2) ? draw(r, 0, 10000) : draw(r, 1, 20)) : w;
            c.line = w == 0 ? "log off" : w == 1 ? "log on" : "log every " + std::to_string(n);
            c.expect_prefix = "ok log every=" + std::to_string(n);
            break;
        }
        case 16: case 17:
            c.kind = Command::mode;
            c.id = ParamId::mode;
            c.raw = draw(r, 0, 1);
            c.line = c.raw ? "mode auto" : "mode manual";
            break;
        case 18: c.kind = Command::defaults; c.line = "defaults"; break;
        default: c.kind = Command::load; c.line = "load"; break;
    }
    // random extra spaces between the words (the protocol allows several)
    if (chance(r, 0.1)) {
        std::string s;
        for (char ch : c.line) s += ch == ' ' ? std::string(size_t(draw(r, 1, 3)), ' ') : std::string(1, ch);
        c.line = s;
    }
    return c;
}

Command random_invalid(Rng& r) {
    Command c;
    c.kind = Command::invalid;
    const ParamId id = random_param(r);
    const std::string name = param_name(id);
    const bool decimal = !param_is_enum(id);
    switch (draw(r, 0, 10)) {
        case 0:  // beyond the range (decimal) / no such choice (enumeration)
            if (decimal) {
                c.line = "set " + name + " " + value_text(id, param_max(id) + draw(r, 1, 100000));
                c.expect_prefix = "err 2";
            } else {
                c.line = "set " + name + " " + (chance(r, 0.5) ? "pid" : "Auto");
                c.expect_prefix = "err 3";
            }
            break;
        case 1:  // not a number: sign, exponent, four decimals, two points, letters
            if (!decimal) return random_invalid(r);
            {
                const char* bad[] = {"-1", "1e3", "1.2345", "1.2.3", "abc", "+2", ".", "1,5", "0x10"};
                c.line = "set " + name + " " + bad[draw(r, 0, 8)];
                c.expect_prefix = "err 1";
            }
            break;
        case 2: c.line = "set foo 1"; c.expect_prefix = "err 5"; break;
        case 3: c.line = chance(r, 0.5) ? "get KR" : "get kr2"; c.expect_prefix = "err 5"; break;
        case 4: {
            const char* bad[] = {"reboot", "SET kr 1", "help", "saveall", "st", "x"};
            c.line = bad[draw(r, 0, 5)];
            c.expect_prefix = "err 4";
            break;
        }
        case 5: c.line = chance(r, 0.5) ? "set " + name : "set"; c.expect_prefix = "err 6"; break;
        case 6: c.line = "set " + name + " 1 2"; c.expect_prefix = "err 7"; break;
        case 7: c.line = "status now"; c.expect_prefix = "err 7"; break;
        case 8: c.line = "set w " + std::string(size_t(draw(r, 65, 120)), '1'); c.expect_prefix = "err 8"; break;
        case 9: {  // a control character inside the line (not LF or CR, which would end it)
            char ch = char(draw(r, 1, 31));
            if (ch == '\n' || ch == '\r') ch = '\t';
            c.line = "get" + std::string(1, ch) + "kr";
            c.expect_prefix = "err 9";
            break;
        }
        default: c.line = "log every 10001"; c.expect_prefix = "err 2"; break;
    }
    return c;
}

std::string random_burst(Rng& r, int max_bytes) {
    const int n = draw(r, 1, max_bytes);
    std::string b;
    for (int i = 0; i < n; ++i) b += char(uint8_t(r()));
    // every line of the burst that is printable and not blank gets a non-printable byte (err 9)
    size_t start = 0;
    for (size_t i = 0; i <= b.size(); ++i) {
        if (i < b.size() && b[i] != '\n' && b[i] != '\r') continue;
        bool printable = true, blank = true;
        for (size_t k = start; k < i; ++k) {
            const uint8_t c = uint8_t(b[k]);
            if (c < 0x20 || c > 0x7E) printable = false;
            if (c != ' ') blank = false;
        }
        if (printable && !blank) b[start] = char(0x01 + draw(r, 0, 8));  // \x01..\x09 but no LF
        start = i + 1;
    }
    return b;
}

int law_refusal(const ParamSet& p) {
    Controller c{};
    const Status s = c.configure(param_algorithm(p), controller_params(p));
    return s == Status::ok ? 0 : 16 + int(s);
}

}  // namespace pssoak
