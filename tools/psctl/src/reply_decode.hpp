// The firmware's replies use numbers for errors, event kinds and the reset cause (docs/protocol.md);
// these turn them into the names of psapp/protocol_codes.hpp, the table the firmware's numbers come
// from. Also the `version` reply: firmware version, protocol, chip.
#pragma once
#include <string>

namespace psctl {

struct FirmwareId {
    std::string version;  // "0.3.0"
    int protocol = 1;     // "p3"; a firmware from before the protocol had a number says none: 1
    std::string mcu;      // "atmega88"; empty before protocol 2
};
// From the text after "ok " of `version` ("pscontrol 0.3.0 p3 atmega88"); false if it is not pscontrol's.
bool parse_firmware_id(const std::string& reply, FirmwareId& id);

// "err 2" -> "out of range"; an unknown number -> "error 99 (unknown to this psctl)".
std::string error_text(const std::string& err_line);
// "ev 12 345 8 0" -> "ev seq=12 n=345 saved slot=0"; a line that is not one is returned as it is.
std::string event_text(const std::string& ev_line);
// status's "reset=1" -> "reset=power-on" (the rest of the reply as it is).
std::string status_text(const std::string& status_reply);

}  // namespace psctl
