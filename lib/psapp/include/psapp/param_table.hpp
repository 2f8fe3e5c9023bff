// The parameter table: every setting the firmware has, with its name, unit, fixed-point format, range
// and default. The firmware shell, the EEPROM record, psctl's parameter files and docs/protocol.md all
// come from this one table.
//
// Values are int32 "raw" numbers: a decimal parameter holds thousandths (kr 1.000 is 1000, tv 0.110 s is
// 110, w 3.000 V is 3000), an enumeration holds the index of its choice.
#pragma once
#include <stdint.h>

#include "pscontrol/controller.hpp"

namespace pscontrol {

enum class ParamId : uint8_t { algo = 0, mode, kr, ti, td, tv, eps, w, m, wsrc, count };
constexpr uint8_t kParamCount = uint8_t(ParamId::count);

constexpr uint8_t kEnumeration = 0xFF;
constexpr uint8_t kDecimals = 3;  // every decimal parameter has three places

// The table's fields one at a time, read where they are (in flash on the AVR): no entry is copied out.
// Every `id` given to these functions must be < kParamCount.
// (pure: a field param_info() reads and nobody uses is not read at all)
__attribute__((pure)) const char* param_name(ParamId id);  // in flash on the AVR (print it with line_P)
// The table's words by index (in flash on the AVR): the names in ParamId order, then the choices
__attribute__((pure)) const char* param_word(uint8_t i);
// An enumeration's first choice as its word index (its value v is word first_choice + v); 0: a decimal
__attribute__((pure)) uint8_t first_choice(ParamId id);
__attribute__((pure)) bool param_is_enum(ParamId id);
__attribute__((pure)) int32_t param_min(ParamId id);
__attribute__((pure)) int32_t param_max(ParamId id);
__attribute__((pure)) int32_t param_def(ParamId id);
// min <= v <= max: what a stored record is checked with (cheaper on the AVR than param_info's min/max)
__attribute__((pure)) bool param_in_range(ParamId id, int32_t v);

struct ParamInfo {
    const char* name;  // in flash on the AVR
    uint8_t decimals;  // kDecimals, or kEnumeration
    int32_t min, max, def;
};
// The whole entry, for the host (psctl, tests); the firmware reads the fields it needs.
inline ParamInfo param_info(ParamId id) {
    return {param_name(id), param_is_enum(id) ? kEnumeration : kDecimals, param_min(id), param_max(id),
            param_def(id)};
}
// Finds a parameter by name; returns false if there is none.
bool find_param(const char* name, ParamId& id);

// The index of `word` among the n "\0"-separated words from `list` (in flash on the AVR); n if none.
__attribute__((pure)) uint8_t find_word(const char* word, const char* list, uint8_t n);
// Word i of a "\0"-separated list (in flash on the AVR).
__attribute__((pure)) const char* word_at(const char* list, uint8_t i);

enum class ParseResult : uint8_t { ok = 0, bad_number, out_of_range, unknown_choice };
const char* parse_result_text(ParseResult r);

// Digits [ '.' digits ] -> the number in units of 10^-decimals ("1.25", 3 -> 1250): at most `decimals`
// fraction and 10 - decimals integer digits, no sign, no exponent; a value beyond 32 bits saturates (out
// of every range); for text that is no such number, a value with kNotANumber's top byte (the rest is
// whatever the digits made: one instruction). In registers: no memory that the caller reads back.
constexpr uint32_t kNotANumber = 0xFF000000;  // above the saturated maximum, 0x18FFFFFF * 10 + 9
// its top byte alone tells it (one compare)
inline bool not_a_number(uint32_t v) { return uint8_t(v >> 24) == uint8_t(kNotANumber >> 24); }
uint32_t parse_decimal(const char* text, uint8_t decimals);
// The same as bad_number or ok, `v` written only when ok.
inline ParseResult parse_decimal(const char* text, uint8_t decimals, uint32_t& v) {
    const uint32_t n = parse_decimal(text, decimals);
    if (not_a_number(n)) return ParseResult::bad_number;
    v = n;
    return ParseResult::ok;
}
// "1.25" -> 1250; enumerations by name. Range-checked. Nothing written on error.
ParseResult parse_param(ParamId id, const char* text, int32_t& raw);
// The text of an enumeration's value where it is (in flash on the AVR): its choice, "?" if it is none;
// nullptr for a decimal parameter. (The firmware, whose values are all range-checked, prints
// param_word(first_choice(id) + v) instead: shell.cpp.)
const char* choice_word(ParamId id, int32_t raw);
// raw -> "1.250" / "ps"; returns the length written (buf >= 16 bytes).
uint8_t format_param(ParamId id, int32_t raw, char* buf);
// u in decimal with `decimals` digits after a point ("0.037" for 37, 3; "42" for 42, 0); returns the
// length written (buf >= 12 bytes). No division: bitwise, fast enough for a reply piece a pass.
uint8_t format_decimal(uint32_t u, uint8_t decimals, char* buf);
// u /= 10, the remainder returned: no division routine linked (the firmware prints digits with it too)
uint8_t div10(uint32_t& u);

// The whole set, as stored and as the shell shows it.
struct ParamSet {
    int32_t v[kParamCount];
    int32_t get(ParamId id) const { return v[uint8_t(id)]; }
    // not inlined: the address arithmetic and four stores once, not at every caller (the firmware's)
    __attribute__((noinline)) void set(ParamId id, int32_t raw) { v[uint8_t(id)] = raw; }
};
void default_params(ParamSet& p);
bool params_in_range(const ParamSet& p);

// What the controller needs from a set: the algorithm and its physical parameters.
Algorithm param_algorithm(const ParamSet& p);
ControllerParams controller_params(const ParamSet& p);

// Setpoint source (wsrc)
enum class SetpointSource : uint8_t { command = 0, potentiometer = 1 };

// Host-only: unit and a one-line description, for parameter files and docs.
#if !defined(__AVR__)
const char* param_unit(ParamId id);
const char* param_description(ParamId id);
#endif

}  // namespace pscontrol
