#include "ee_writer.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>

namespace {
struct Job {
    const uint8_t* src;
    uint16_t offset;  // EEPROM address - src: one pointer walks both (smaller than two)
    uint8_t left;     // bytes to go + 1 while a job runs (the last call reports the end), 0 when idle
} g_job;

// The job reached through a pointer register: LDD/STD with a displacement (2 bytes), not LDS/STS (4)
Job& job() {
    Job* j = &g_job;
    asm("" : "+b"(j));  // the compiler forgets that the address is a constant
    return *j;
}

bool ee_ready() { return !(EECR & _BV(EEPE)); }

// The byte at a (the EEPROM must be ready); EEAR keeps a for a write that follows.
uint8_t ee_get(uint16_t a) {
    EEAR = a;
    EECR |= _BV(EERE);
    return EEDR;
}
}  // namespace

__attribute__((noinline)) bool ee_begin(uint16_t address, const uint8_t* bytes, uint8_t n) {
    Job& j = job();
    if (j.left) return false;
    j.src = bytes;
    j.offset = uint16_t(address - uint16_t(bytes));
    j.left = uint8_t(n + 1);
    return true;
}

bool ee_service() {
    Job& j = job();
    // Unchanged bytes are skipped in the same call; a changed one starts its write (EEPE busy 3.4 ms) and
    // ends the call; the job ends at the first call that finds the EEPROM ready after its last byte.
    while (j.left && ee_ready()) {
        if (--j.left == 0) return true;
        const uint8_t* s = j.src++;
        const uint8_t v = *s;
        if (ee_get(uint16_t(uint16_t(s) + j.offset)) != v) {
            EEDR = v;  // EEAR still addresses the byte
            const uint8_t sreg = SREG;
            cli();  // EEPE must follow EEMPE within 4 cycles
            EECR |= _BV(EEMPE);
            EECR |= _BV(EEPE);
            SREG = sreg;
            return false;  // one byte per call, whatever the EEPROM reports next
        }
    }
    return false;
}

uint8_t ee_read(uint16_t address, uint8_t* bytes, uint8_t n) {
    while (!ee_ready()) {
    }
    uint8_t all = 0xFF;
    // do all &= (*bytes++ = ee_get(address++)); while (--n);  in assembler: the compiler derives the
    // address from `bytes` with MOVWs and a 16-bit subtraction (8 B more)
    asm volatile(
        "1: out %[earh], %B[a]\n\t"
        "out %[earl], %A[a]\n\t"
        "sbi %[eecr], %[eere]\n\t"
        "in __tmp_reg__, %[eedr]\n\t"
        "st %a[p]+, __tmp_reg__\n\t"
        "and %[all], __tmp_reg__\n\t"
        "adiw %[a], 1\n\t"
        "dec %[n]\n\t"
        "brne 1b"
        : [a] "+w"(address), [p] "+e"(bytes), [all] "+r"(all), [n] "+r"(n)
        : [earh] "n"(_SFR_IO_ADDR(EEARH)), [earl] "n"(_SFR_IO_ADDR(EEARL)), [eecr] "n"(_SFR_IO_ADDR(EECR)),
          [eere] "n"(EERE), [eedr] "n"(_SFR_IO_ADDR(EEDR))
        : "memory");
    return all;
}
