// The event ring's consistency, read from the EEPROM bytes (psapp/eeprom_layout.hpp): every entry that
// decodes sits at its seq's place (seq % 32), the valid entries' seqs are one run of consecutive numbers
// (the writer copies them in seq order), and an entry that does not decode is blank or the one a power
// cut tore.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "psapp/eeprom_layout.hpp"

namespace pssoak {

struct RingCheck {
    std::string problem;  // empty: consistent
    std::vector<pscontrol::Event> entries;  // the valid ones, oldest first
    int torn = 0;                            // entries neither blank nor valid
};

// torn_address: the byte a power cut left arbitrary (-1: none); its entry may fail to decode.
RingCheck check_ring(const std::vector<uint8_t>& eeprom, int torn_address);

// The newest valid parameter record (decode_record of both slots, newest_slot); false if none.
bool newest_record(const std::vector<uint8_t>& eeprom, pscontrol::ParamSet& p, uint16_t& seq);

}  // namespace pssoak
