// The parameter store: two EEPROM slots with a sequence number and a CRC-16 (layout in
// lib/psapp/include/psapp/eeprom_layout.hpp). A save writes the older slot; a power cut at any
// instant leaves the newer valid record untouched. Saves run in the background.
#pragma once
#include <stdint.h>

#include "psapp/eeprom_layout.hpp"

struct StoreState {
    uint8_t bad;      // bit i: slot i neither valid nor blank (a torn save, an older layout, garbage)
    uint16_t seq[2];  // seq[newest] only (the newest record's sequence number)
    int8_t newest;    // -1: no valid record
};

// Loads the newest valid record into p; false (p untouched) if there is none.
bool store_load(pscontrol::ParamSet& p, StoreState& st);
bool store_save_begin(const pscontrol::ParamSet& p);  // false if a save is already running
bool store_busy();  // a save is running (`load` is refused meanwhile: the newest record is changing)
// Drives a running save; returns true once when it has finished, with the result in ok/slot/seq.
bool store_service(bool& ok, uint8_t& slot, uint16_t& seq);
