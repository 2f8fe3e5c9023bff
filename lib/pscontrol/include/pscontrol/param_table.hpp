// The parameter table: every setting the firmware has, with its name, unit, fixed-point format, range
// and default. The firmware shell, the EEPROM record, psctl's parameter files and docs/protocol.md all
// come from this one table.
//
// Values are int32 "raw" numbers: a decimal parameter with `decimals` = 3 holds thousandths (kr 1.000 is
// 1000, tv 0.110 s is 110, w 3.000 V is 3000), an enumeration holds the index of its choice.
#pragma once
#include <stdint.h>

#include "pscontrol/controller.hpp"

namespace pscontrol {

enum class ParamId : uint8_t { algo = 0, mode, kr, ti, td, tv, eps, w, m, wsrc, count };
constexpr uint8_t kParamCount = uint8_t(ParamId::count);

struct ParamInfo {
    char name[6];
    uint8_t decimals;  // decimal places of the text form; 0xFF for an enumeration
    uint8_t choices;   // enumeration: index into the choice lists (see choice_name)
    int32_t min, max, def;
};
constexpr uint8_t kEnumeration = 0xFF;

// Reads entry `id` of the table (from flash on the AVR).
ParamInfo param_info(ParamId id);
// The name of entry `id`, where it is: in flash on the AVR (read it with pgm_read_byte / line_P).
const char* param_name(ParamId id);
// Finds a parameter by name; returns false if there is none.
bool find_param(const char* name, ParamId& id);

// The text of choice `value` of an enumeration parameter into buf (>= 13 bytes); false if out of range.
bool choice_name(ParamId id, int32_t value, char* buf);

enum class ParseResult : uint8_t { ok = 0, bad_number, out_of_range, unknown_choice };
const char* parse_result_text(ParseResult r);

// "1.25" -> 1250 for 3 decimals; enumerations by name. Range-checked. Nothing written on error.
ParseResult parse_param(ParamId id, const char* text, int32_t& raw);
// raw -> "1.250" / "ps"; returns the length written (buf >= 16 bytes).
uint8_t format_param(ParamId id, int32_t raw, char* buf);
// u in decimal with `decimals` digits after a point ("0.037" for 37, 3; "42" for 42, 0); returns the
// length written (buf >= 12 bytes).
uint8_t format_decimal(uint32_t u, uint8_t decimals, char* buf);

// The whole set, as stored and as the shell shows it.
struct ParamSet {
    int32_t v[kParamCount];
    int32_t get(ParamId id) const { return v[uint8_t(id)]; }
    void set(ParamId id, int32_t raw) { v[uint8_t(id)] = raw; }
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
