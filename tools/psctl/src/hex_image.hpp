// An application image for `psctl flash`, checked before the board is reset into its bootloader: a bad
// file must not stop the controller for the bootloader's 8 s and then fail.
#pragma once
#include <cstdint>
#include <string>

namespace psctl {

struct BootPart {
    const char* mcu;  // "atmega168"
    unsigned flash_bytes, page_bytes;
};

// The chip an avrdude part name means (m168, atmega168, ATmega168), with its application area
// [0, app_limit): flash minus psboot's boot section minus the validity record's page
// (bootloader/boot_layout.h). Throws std::invalid_argument naming the chips psboot is built for.
struct AppArea {
    std::string mcu;
    unsigned flash_bytes, app_limit;
};
AppArea app_area(const std::string& part);

struct HexSummary {
    uint32_t lowest = 0, end = 0;  // data in [lowest, end)
    uint32_t data_bytes = 0;
    uint16_t word0 = 0xFFFF, word1 = 0xFFFF;  // the first two instruction words (the reset vector)
};
// Parses Intel HEX text (records 00 data, 01 end, 02/04 extended address, 03/05 start address):
// hex digits, lengths and checksums, an end record with nothing after it, at least one data byte.
// Throws std::invalid_argument "ORIGIN:LINE: ..." at the first error.
HexSummary parse_intel_hex(const std::string& text, const std::string& origin);

// The file, parsed, and checked to be an application for that chip: inside the application area, from
// address 0, and with the vector table of the chip's size (2-word jmp above 8 KB of flash, where avr-gcc
// builds them; 1-word rjmp on the 8 KB ATmega88, which has no jmp). Throws std::invalid_argument.
HexSummary check_application_hex(const std::string& path, const AppArea& area);

}  // namespace psctl
