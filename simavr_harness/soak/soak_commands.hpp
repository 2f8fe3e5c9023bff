// The soak's random command streams, generated from the parameter table (psapp/param_table.hpp: one
// source of truth for names, ranges and the text form) and a model of what the firmware must then hold.
//   valid:   a `set` of any parameter to a random in-range value (in one of its accepted text forms), get,
//            status, version, events, log on/off/every N, mode, defaults, load; the expected reply and
//            the set afterwards come from the host build of the same table and laws (pscontrol::Controller
//            refuses what the firmware's law refuses, err 16 + Status).
//   invalid: every error of docs/protocol.md that input can cause (bad number, out of range, unknown
//            choice/command/parameter, missing/too many arguments, line too long, bad character).
//   bursts:  random bytes; every non-blank line of them holds a non-printable byte, so it is `err 9` (or
//            8 / 10), never a command by chance.
#pragma once
#include <cstdint>
#include <random>
#include <string>

#include "psapp/param_table.hpp"

namespace pssoak {

using Rng = std::mt19937;

// A draw in [lo, hi] from the stream's own 32-bit values (the standard fixes mt19937, not its
// distributions, so the same seed gives the same run on every library).
int32_t draw(Rng& r, int32_t lo, int32_t hi);
bool chance(Rng& r, double p);

// The firmware's text of a value ("1.250", "ps").
std::string value_text(pscontrol::ParamId id, int32_t raw);
// `get`'s reply for a whole set.
std::string get_reply(const pscontrol::ParamSet& p);

struct Command {
    std::string line;
    enum Kind { set, get_all, get_one, status, version, events, log, mode, defaults, load, invalid } kind;
    pscontrol::ParamId id = pscontrol::ParamId::algo;  // set, get_one, mode
    int32_t raw = 0;                                   // set, mode
    std::string expect_prefix;  // invalid: "err" or "err N"; log: the full reply
};

// A random valid command (its reply is checked against the model by the caller).
Command random_valid(Rng& r);
// A `set` of a random parameter to a random valid value, in a random accepted spelling.
Command random_set(Rng& r);
Command set_command(pscontrol::ParamId id, int32_t raw, const std::string& text);
// A random invalid line and the error it must get.
Command random_invalid(Rng& r);
// Random bytes (no LF/CR inside a line that could make it a command); ends without a newline.
std::string random_burst(Rng& r, int max_bytes);

// What the firmware's `set` does to `p` (control_set): the new set, or the law's refusal (0: ok).
int law_refusal(const pscontrol::ParamSet& p);

}  // namespace pssoak
