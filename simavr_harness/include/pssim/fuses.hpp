// The fuse and lock bytes of the simulated chip. simavr 1.6 applies no fuses and answers a fuse read
// (LPM right after SPMCSR = BLBSET | SPMEN) with the flash byte at Z; the Simulator answers it with
// these values instead (docs/simulation.md). They are what a programmed board reads back, nothing else:
// the clock, BOOTSZ and BOOTRST are not applied from them.
#pragma once
#include <cstdint>
#include <string>

namespace pssim {

struct Fuses {
    uint8_t low = 0xFF, high = 0xFF, extended = 0xFF, lock = 0xFF;  // erased: all unprogrammed
    bool operator==(const Fuses& o) const {
        return low == o.low && high == o.high && extended == o.extended && lock == o.lock;
    }
};

// The fuses docs/bootloader.md burns for the device: ATmega88/168 E2 DD FC, lock EF (8 MHz internal RC,
// BOD 2.7 V, BOOTSZ 512 words, BOOTRST, BLB11); the ATmega328p's equivalents (BOOTSZ and BOOTRST sit
// in its high fuse, BODLEVEL in the extended one): E2 DC FD, lock EF.
Fuses documented_fuses(const std::string& mcu);

// "L,H,E,LOCK" as hex bytes (E2,DD,FC,EF or 0xE2,...); throws InputError naming --fuses.
Fuses parse_fuses(const std::string& spec);

// What an LPM with BLBSET reads for Z = 0 (low), 1 (lock), 2 (extended), 3 (high); -1 for other Z.
int fuse_byte_for_z(const Fuses& f, uint16_t z);

}  // namespace pssim
