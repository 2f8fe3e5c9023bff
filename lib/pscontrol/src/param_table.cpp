#include "pscontrol/param_table.hpp"

#include <string.h>

#include "pscontrol/flash_data.hpp"

namespace pscontrol {
namespace {

// The firmware's shortest T_v: the laws run at 1 ms (kTsMsMin), but a `set` of a law parameter redesigns
// the law in the main loop, which takes milliseconds on the 8 MHz AVR: commands back to back cost samples
// at T_v = 1, 2 and 3 ms, none at 5 ms (measured: tests/firmware/test_shell.cpp,
// CommandsCostNoSamplesAtTheShortestTv).
constexpr uint16_t kTvMsMinFirmware = 5;
static_assert(kTvMsMinFirmware >= kTsMsMin, "within the laws' range");

// name, decimals, choices, min, max, default. The defaults are Chamraz & Balogh's PS (section 4.1).
const ParamInfo kTable[kParamCount] PSC_FLASH = {
    {"algo", kEnumeration, 0, 0, 4, 0},        // ps
    {"mode", kEnumeration, 1, 0, 1, 1},        // automatic
    {"kr", 3, 0, 0, kKpMilliMax, 1000},        // K_R = 1
    {"ti", 3, 0, 0, int32_t(kTiMsMax), 500},   // T_I = 0.5 s (0 = no integral action)
    {"td", 3, 0, 0, int32_t(kTdMsMax), 0},     // T_D
    {"tv", 3, 0, kTvMsMinFirmware, kTsMsMax, 110},  // T_v = 0.11 s
    {"eps", 3, 0, 0, 1000, 1000},              // epsilon = 1
    {"w", 3, 0, 0, 5000, 0},                   // setpoint, V
    {"m", 3, 0, 0, 5000, 0},                   // manual output, V
    {"wsrc", kEnumeration, 2, 0, 1, 0},        // setpoint from the command line
};

// Enumeration choices, "\0"-separated: algo (5, from 0), mode (2, from 5), wsrc (2, from 7).
const char kChoices[] PSC_FLASH = "ps\0euler-pi\0euler-pid\0bilinear-pi\0bilinear-pid\0manual\0auto\0uart\0pot";
const uint8_t kChoiceStart[] PSC_FLASH = {0, 5, 7};

// Powers of ten for format_decimal: digits by subtraction, not by 32-bit division (libgcc's takes ~650
// cycles a digit: a `get` of every parameter would cost the controller samples at T_v = 1 ms).
const uint32_t kPow10[10] PSC_FLASH = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};

const char kParseText[] PSC_FLASH = "ok\0bad number\0out of range\0unknown choice\0";

}  // namespace

ParamInfo param_info(ParamId id) {
    ParamInfo p;
    psc_flash_copy(&p, &kTable[uint8_t(id) < kParamCount ? uint8_t(id) : 0], sizeof p);
    return p;
}

const char* param_name(ParamId id) { return kTable[uint8_t(id) < kParamCount ? uint8_t(id) : 0].name; }

bool find_param(const char* name, ParamId& id) {
    // every name in the table ends within its field, so a longer word cannot match
    static_assert(sizeof kTable[0].name == 6, "names of at most 5 characters");
    for (uint8_t i = 0; i < kParamCount; ++i) {
        if (psc_flash_strcmp(name, kTable[i].name) == 0) {
            id = ParamId(i);
            return true;
        }
    }
    return false;
}

// The text of choice `value` of enumeration p, where it is (in flash on the AVR).
static const char* choice_text(const ParamInfo& p, int32_t value) {
    const char* c = kChoices;
    for (uint8_t i = uint8_t(psc_flash_byte(&kChoiceStart[p.choices]) + value); i; --i)
        while (psc_flash_byte(c++)) {
        }
    return c;
}

bool choice_name(ParamId id, int32_t value, char* buf) {
    const ParamInfo p = param_info(id);
    if (p.decimals != kEnumeration || value < p.min || value > p.max) return false;
    for (const char* c = choice_text(p, value); (*buf++ = char(psc_flash_byte(c++))) != 0;) {
    }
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
        for (int32_t v = p.min; v <= p.max; ++v) {
            if (psc_flash_strcmp(text, choice_text(p, v)) == 0) {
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
    return format_decimal(uint32_t(raw), p.decimals, buf);  // every range starts at 0 or above
}

uint8_t format_decimal(uint32_t u, uint8_t decimals, char* buf) {
    char* out = buf;
    for (uint8_t i = 10; i--;) {
        const uint32_t pow = psc_flash_u32(&kPow10[i]);
        char d = '0';
        while (u >= pow) {
            u -= pow;
            ++d;
        }
        if (d != '0' || out != buf || i <= decimals) {  // no leading zeros, but "0.037"
            if (decimals && i == decimals - 1) *out++ = '.';
            *out++ = d;
        }
    }
    *out = 0;
    return uint8_t(out - buf);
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
