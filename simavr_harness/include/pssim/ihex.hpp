// Intel HEX images, validated record by record before anything is loaded (simavr 1.6's reader prints
// "invalid checksum" and loads the file anyway): syntax, byte count, checksum, record type, addresses
// inside the flash, and the end-of-file record. Any fault throws InputError("FILE:LINE: reason").
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace pssim {

struct HexChunk {
    uint32_t address;           // byte address of data[0]
    std::vector<uint8_t> data;  // contiguous bytes
};

// The flash bytes of `path` as contiguous chunks in file order. flash_size bounds every data byte;
// records at 0x810000 and above (avr-objcopy's EEPROM address space) are skipped, as the harness
// loads the EEPROM from --eeprom.
std::vector<HexChunk> read_intel_hex(const std::string& path, uint32_t flash_size);

}  // namespace pssim
