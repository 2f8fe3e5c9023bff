#include "ee_writer.hpp"

#include <avr/eeprom.h>

namespace {
struct Job {
    const uint8_t* src;
    uint16_t address;
    uint8_t n, pos;
    bool active;
} g_job;
}  // namespace

bool ee_begin(uint16_t address, const uint8_t* bytes, uint8_t n) {
    Job& j = g_job;
    if (j.active) return false;
    j = {bytes, address, n, 0, true};
    return true;
}

bool ee_service() {
    Job& j = g_job;
    // Unchanged bytes are skipped in the same call; a changed one starts its write (EEPE busy 3.4 ms) and
    // ends the call; the job ends at the first call that finds the EEPROM ready after its last byte.
    while (j.active && eeprom_is_ready()) {
        if (j.pos == j.n) {
            j.active = false;
            return true;
        }
        uint8_t* a = reinterpret_cast<uint8_t*>(j.address + j.pos);
        const uint8_t v = j.src[j.pos++];
        if (eeprom_read_byte(a) != v) {
            eeprom_write_byte(a, v);
            return false;  // one byte per call, whatever the EEPROM reports next
        }
    }
    return false;
}

void ee_read(uint16_t address, uint8_t* bytes, uint8_t n) {
    eeprom_read_block(bytes, reinterpret_cast<const void*>(address), n);
}
