#include "pscontrol/param_table.hpp"

#include <string.h>

#include "pscontrol/flash_data.hpp"

namespace pscontrol {
namespace {

// name, decimals, choices, min, max, default. The defaults are Chamraz & Balogh's PS (section 4.1).
const ParamInfo kTable[kParamCount] PSC_FLASH = {
    {"algo", kEnumeration, 0, 0, 4, 0},        // ps
    {"mode", kEnumeration, 1, 0, 1, 1},        // automatic
    {"kr", 3, 0, 0, kKpMilliMax, 1000},        // K_R = 1
    {"ti", 3, 0, 0, int32_t(kTiMsMax), 500},   // T_I = 0.5 s (0 = no integral action)
    {"td", 3, 0, 0, int32_t(kTdMsMax), 0},     // T_D
    {"tv", 3, 0, kTsMsMin, kTsMsMax, 110},     // T_v = 0.11 s
    {"eps", 3, 0, 0, 1000, 1000},              // epsilon = 1
    {"w", 3, 0, 0, 5000, 0},                   // setpoint, V
    {"m", 3, 0, 0, 5000, 0},                   // manual output, V
    {"wsrc", kEnumeration, 2, 0, 1, 0},        // setpoint from the command line
};

// Enumeration choices, 13 bytes each: algo (5), mode (2), wsrc (2).
const char kChoices[][13] PSC_FLASH = {"ps", "euler-pi", "euler-pid", "bilinear-pi", "bilinear-pid",
                                       "manual", "auto", "uart", "pot"};
const uint8_t kChoiceStart[] PSC_FLASH = {0, 5, 7};

const char kParseText[] PSC_FLASH = "ok\0bad number\0out of range\0unknown choice\0";

}  // namespace

ParamInfo param_info(ParamId id) {
    ParamInfo p;
    psc_flash_copy(&p, &kTable[uint8_t(id) < kParamCount ? uint8_t(id) : 0], sizeof p);
    return p;
}

bool find_param(const char* name, ParamId& id) {
    for (uint8_t i = 0; i < kParamCount; ++i) {
        const ParamInfo p = param_info(ParamId(i));
        if (strncmp(p.name, name, sizeof p.name) == 0 && strlen(name) < sizeof p.name) {
            id = ParamId(i);
            return true;
        }
    }
    return false;
}

bool choice_name(ParamId id, int32_t value, char* buf) {
    const ParamInfo p = param_info(id);
    if (p.decimals != kEnumeration || value < p.min || value > p.max) return false;
    const uint8_t start = psc_flash_byte(&kChoiceStart[p.choices]);
    psc_flash_copy(buf, kChoices[start + value], 13);
    return true;
}

const char* parse_result_text(ParseResult r) {  // in flash on the AVR, like status_text
    const char* p = kParseText;
    for (uint8_t i = uint8_t(r); i; --i)
        while (psc_flash_byte(p++)) {
        }
    return p;
}

ParseResult parse_param(ParamId id, const char* text, int32_t& raw) {
    const ParamInfo p = param_info(id);
    if (p.decimals == kEnumeration) {
        char name[13];
        for (int32_t v = p.min; v <= p.max; ++v) {
            choice_name(id, v, name);
            if (strcmp(name, text) == 0) {
                raw = v;
                return ParseResult::ok;
            }
        }
        return ParseResult::unknown_choice;
    }
    // digits [ '.' digits ]: at most 7 integer and `decimals` fraction digits, no sign, no exponent
    uint32_t v = 0;
    uint8_t ints = 0, fracs = 0;
    bool dot = false;
    for (const char* s = text; *s; ++s) {
        if (*s == '.' && !dot && ints) {
            dot = true;
        } else if (*s >= '0' && *s <= '9') {
            if (dot ? ++fracs > p.decimals : ++ints > 7) return ParseResult::bad_number;
            v = v * 10 + uint8_t(*s - '0');
        } else {
            return ParseResult::bad_number;
        }
    }
    if (!ints || (dot && !fracs)) return ParseResult::bad_number;  // "", ".5", "1."
    while (fracs++ < p.decimals) v *= 10;
    if (int32_t(v) < p.min || int32_t(v) > p.max) return ParseResult::out_of_range;
    raw = int32_t(v);
    return ParseResult::ok;
}

uint8_t format_param(ParamId id, int32_t raw, char* buf) {
    const ParamInfo p = param_info(id);
    if (p.decimals == kEnumeration) {
        if (!choice_name(id, raw, buf)) strcpy(buf, "?");
        return uint8_t(strlen(buf));
    }
    // digits right to left, the point after `decimals` of them (every range starts at 0 or above)
    char tmp[16];
    uint8_t n = 0;
    uint32_t u = uint32_t(raw);
    while (u || n <= p.decimals) {
        if (n == p.decimals && n) tmp[n++] = '.';
        tmp[n++] = char('0' + u % 10);
        u /= 10;
    }
    for (uint8_t i = 0; i < n; ++i) buf[i] = tmp[n - 1 - i];
    buf[n] = 0;
    return n;
}

void default_params(ParamSet& s) {
    for (uint8_t i = 0; i < kParamCount; ++i) s.v[i] = param_info(ParamId(i)).def;
}

bool params_in_range(const ParamSet& s) {
    for (uint8_t i = 0; i < kParamCount; ++i) {
        const ParamInfo p = param_info(ParamId(i));
        if (s.v[i] < p.min || s.v[i] > p.max) return false;
    }
    return true;
}

Algorithm param_algorithm(const ParamSet& p) { return Algorithm(uint8_t(p.get(ParamId::algo))); }

ControllerParams controller_params(const ParamSet& p) {
    return {uint16_t(p.get(ParamId::kr)), uint32_t(p.get(ParamId::ti)), uint32_t(p.get(ParamId::td)),
            uint16_t(p.get(ParamId::tv))};
}

#if !defined(__AVR__)
const char* param_unit(ParamId id) {
    static const char* const units[kParamCount] = {"", "", "", "s", "s", "s", "", "V", "V", ""};
    return units[uint8_t(id)];
}
const char* param_description(ParamId id) {
    static const char* const text[kParamCount] = {
        "control law: ps, euler-pi, euler-pid, bilinear-pi, bilinear-pid",
        "manual or auto",
        "gain K_R (K_P)",
        "integral time T_I, 0 = no integral action",
        "derivative time T_D (PID laws)",
        "sampling period T_v",
        "output applied eps * T_v after the sample (0 = at once)",
        "setpoint",
        "manual output",
        "setpoint source: uart (the w parameter) or pot (ADC4)"};
    return text[uint8_t(id)];
}
#endif

}  // namespace pscontrol
