// The numbers of the wire protocol (docs/protocol.md): its version, the error codes of `err N`, the event
// kinds of `ev` lines and the reset cause of `status`. The firmware sends only the numbers (names would
// cost it ~700 bytes of flash); psctl prints the names from the tables here, so that both sides read the
// same table and tests/unit/test_protocol_doc.cpp checks docs/protocol.md against it.
#pragma once
#include <stdint.h>

#include "psapp/eeprom_layout.hpp"  // EventKind: its numbers are also the EEPROM ring's
#include "psapp/param_table.hpp"    // ParseResult
#include "pscontrol/params.hpp"         // Status

namespace pscontrol {

// In `version` as "p3": psctl refuses a board whose protocol it does not know.
constexpr uint8_t kProtocolVersion = 3;

// `err N`. 1..3 are parse_param's results, 16 + s the controller's Status s.
enum class Err : uint8_t {
    bad_number = 1,
    out_of_range = 2,
    unknown_choice = 3,
    unknown_command = 4,
    unknown_parameter = 5,
    missing_argument = 6,
    too_many_arguments = 7,
    line_too_long = 8,   // more than 64 characters
    bad_character = 9,   // outside printable ASCII
    input_lost = 10,     // bytes of the line were lost (the receive buffer overflowed): not run
    busy = 11,           // a save is being written
    no_record = 12,      // load: no valid record in the EEPROM
    save_failed = 13,    // the record did not read back as written
    no_bootloader = 14,  // boot: the boot section is empty
    law = 16,            // 16 + Status: the controller refuses the set (docs/controllers.md)
};
static_assert(uint8_t(Err::bad_number) == uint8_t(ParseResult::bad_number) &&
                  uint8_t(Err::out_of_range) == uint8_t(ParseResult::out_of_range) &&
                  uint8_t(Err::unknown_choice) == uint8_t(ParseResult::unknown_choice),
              "parse results are sent as they are");
inline uint8_t law_error(Status s) { return uint8_t(uint8_t(Err::law) + uint8_t(s)); }

// Bit 7 of an event's arg: the change came from the operator panel (docs/panel.md), not the shell. Set on
// param (0x80 | the parameter), mode-auto and mode-manual (0x80) and saved (0x80 | the slot).
constexpr uint8_t kEventFromPanel = 0x80;

// The reset cause in `status` (reset=N) is the EventKind of the reset's event: 1 power-on, 2 external,
// 3 brown-out, 4 watchdog, 16 bootloader; 0 none of them.

#if !defined(__AVR__)
// Host only: the names. nullptr for a number the protocol does not define.
inline const char* error_name(unsigned code) {
    static const char* const kNames[] = {nullptr,
                                         "bad number",
                                         "out of range",
                                         "unknown choice",
                                         "unknown command",
                                         "unknown parameter",
                                         "missing argument",
                                         "too many arguments",
                                         "line too long",
                                         "bad character",
                                         "input lost (receive buffer overflow)",
                                         "busy (a save is running)",
                                         "no valid record",
                                         "save failed (EEPROM did not verify)",
                                         "no bootloader"};
    if (code < sizeof kNames / sizeof kNames[0]) return kNames[code];
    const unsigned s = code - unsigned(Err::law);
    if (code >= unsigned(Err::law) && s >= 1 && s <= unsigned(Status::coefficients_invalid))
        return status_text(Status(s));
    return nullptr;
}

inline const char* event_name(EventKind k) {
    static const char* const kNames[] = {"none",           "power-on", "external", "brown-out", "watchdog",
                                         "mode-auto",      "mode-manual", "param", "saved",   "loaded",
                                         "defaults",       "eeprom-blank", "eeprom-corrupt", "sat-high",
                                         "sat-low",        "sat-left", "bootloader", "upgraded"};
    static_assert(sizeof kNames / sizeof kNames[0] == unsigned(EventKind::count), "a name for every kind");
    return unsigned(k) < unsigned(EventKind::count) ? kNames[unsigned(k)] : nullptr;
}

// What the arg of an event means: "slot", "bits", "param" (a ParamId), or nullptr (none).
inline const char* event_arg_name(EventKind k) {
    switch (k) {
        case EventKind::param_changed: return "param";
        case EventKind::saved:
        case EventKind::loaded: return "slot";
        case EventKind::eeprom_corrupt: return "bits";
        default: return nullptr;
    }
}

// The kinds the panel makes, whose arg may carry kEventFromPanel.
inline bool event_has_source(EventKind k) {
    return k == EventKind::param_changed || k == EventKind::saved || k == EventKind::mode_auto ||
           k == EventKind::mode_manual;
}

// status's reset=N: "power-on" ... "bootloader", "unknown" for 0.
inline const char* reset_cause_name(unsigned code) {
    if (code >= unsigned(EventKind::count)) return nullptr;  // EventKind(code) would keep its low byte only
    const EventKind k = EventKind(code);
    if (k == EventKind::reset_power_on || k == EventKind::reset_external || k == EventKind::reset_brown_out ||
        k == EventKind::reset_watchdog || k == EventKind::bootloader)
        return event_name(k);
    return code == 0 ? "unknown" : nullptr;
}
#endif

}  // namespace pscontrol
