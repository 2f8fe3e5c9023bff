#include "ee_writer.hpp"

#include <avr/eeprom.h>

namespace {
const uint8_t* g_src;
uint16_t g_address;
uint8_t g_n, g_pos;
bool g_active;
}  // namespace

bool ee_begin(uint16_t address, const uint8_t* bytes, uint8_t n) {
    if (g_active) return false;
    g_src = bytes;
    g_address = address;
    g_n = n;
    g_pos = 0;
    g_active = true;
    return true;
}

bool ee_service() {
    if (!g_active || !eeprom_is_ready()) return false;
    while (g_pos < g_n) {
        uint8_t* a = reinterpret_cast<uint8_t*>(g_address + g_pos);
        const uint8_t v = g_src[g_pos++];
        if (eeprom_read_byte(a) != v) {
            eeprom_write_byte(a, v);  // starts the write; EEPE busy for 3.4 ms
            return false;
        }
    }
    if (!eeprom_is_ready()) return false;
    g_active = false;
    return true;
}

void ee_read(uint16_t address, uint8_t* bytes, uint8_t n) {
    eeprom_read_block(bytes, reinterpret_cast<const void*>(address), n);
}
