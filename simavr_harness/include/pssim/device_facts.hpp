// What the harness needs to know about the simulated device, read from libsimavr's core for it (which
// fills them from avr-libc's device header, avr/io*.h, when Debian builds simavr), never written down
// here: the ATmega88/168 end their SRAM at 0x4FF, the ATmega328P at 0x8FF, and a literal would paint
// and watch the wrong memory on the other parts.
#pragma once
#include <cstdint>
#include <string>

struct avr_t;

namespace pssim {

struct DeviceFacts {
    std::string mcu;              // "atmega328p" (the Simulator's name; simavr's core says "atmega328")
    uint16_t sram_start = 0;      // RAMSTART (data-space address of the first SRAM byte)
    uint16_t ramend = 0;          // RAMEND (the last SRAM byte; the initial stack pointer)
    uint32_t flash_bytes = 0;     // FLASHEND + 1
    uint32_t eeprom_bytes = 0;    // E2END + 1
    uint16_t spm_page_bytes = 0;  // SPM_PAGESIZE
    uint16_t mcusr = 0;           // data-space addresses: MCUSR (reset flags), SPL, SPH, SPMCSR
    uint16_t spl = 0, sph = 0, spmcsr = 0;
    uint8_t porf = 0, extrf = 0;  // MCUSR bit masks
    uint8_t spmen = 0, pgers = 0, pgwrt = 0, blbset = 0, rwwsre = 0;  // SPMCSR bit masks
    int sram_bytes() const { return int(ramend) - int(sram_start) + 1; }
};

// The facts of an initialised simavr core (avr_make_mcu_by_name + avr_init).
DeviceFacts device_facts(const avr_t* avr);

}  // namespace pssim
