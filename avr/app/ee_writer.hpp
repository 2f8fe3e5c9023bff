// Non-blocking EEPROM writes: one job (address, bytes) at a time, one byte per call of ee_service()
// when the EEPROM is ready, and only bytes that differ are written. A write takes 3.4 ms; the control
// loop never waits for it. The EEPROM registers are used directly (a few instructions, smaller than
// avr-libc's eeprom_* routines).
#pragma once
#include <stdint.h>

// false if a job is running; the job increments `done` when it has finished (its owner's state moves on
// then, without a call of its own: one writer call in the main loop serves the store and the event log)
bool ee_begin(uint16_t address, const uint8_t* bytes, uint8_t n, uint8_t& done);
void ee_service();  // the main loop's, every pass
// Waits for a byte write in progress (<= 3.4 ms); returns the AND of the bytes (0xFF: erased, blank)
uint8_t ee_read(uint16_t address, uint8_t* bytes, uint8_t n);

