#include "ee_writer.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <stddef.h>

namespace {
struct Job {
    const uint8_t* src;
    uint16_t offset;  // EEPROM address - src: one pointer walks both (smaller than two)
    uint8_t left;     // bytes to go + 1 while a job runs (the last call reports the end), 0 when idle
    uint8_t* done;    // incremented at the end
} g_job;

// The job reached through a pointer register: LDD/STD with a displacement (2 bytes), not LDS/STS (4)
Job& job() {
    Job* j = &g_job;
    asm("" : "+b"(j));  // the compiler forgets that the address is a constant
    return *j;
}

bool ee_ready() { return !(EECR & _BV(EEPE)); }

}  // namespace

__attribute__((noinline)) bool ee_begin(uint16_t address, const uint8_t* bytes, uint8_t n, uint8_t& done) {
    Job& j = job();
    if (j.left) return false;
    j.done = &done;
    j.src = bytes;
    j.offset = uint16_t(address - uint16_t(bytes));
    j.left = uint8_t(n + 1);
    return true;
}

// Unchanged bytes are skipped in the same call; a changed one starts its write (EEPE busy 3.4 ms) and
// ends the call; the job ends at the first call that finds the EEPROM ready after its last byte. In C:
//   while (ee_ready() && j.left) {
//       if (--j.left == 0) { ++*j.done; return; }
//       const uint8_t* s = j.src++;
//       if (ee_get(uint16_t(s) + j.offset) != *s) { EEDR = *s; (EEMPE, EEPE with interrupts off); return; }
//   }
// In assembler: 8 B less (the compiler tests `left` after the decrement again, and moves the pointers
// through MOVWs)
void ee_service() {
    static_assert(offsetof(Job, src) == 0, "ld for src");
    asm volatile(
        "ldi r30, lo8(%[job])\n\t"
        "ldi r31, hi8(%[job])\n"
        "1:\n\t"
        "sbic %[eecr], %[eepe]\n\t"
        "rjmp 9f\n\t"
        "ldd r24, Z+%[left]\n\t"
        "subi r24, 1\n\t"
        "brcs 9f\n\t"                  // left was 0: no job
        "std Z+%[left], r24\n\t"
        "brne 2f\n\t"
        "ldd r26, Z+%[done]\n\t"       // the end: ++*done
        "ldd r27, Z+%[done]+1\n\t"
        "ld r24, X\n\t"
        "inc r24\n\t"
        "st X, r24\n\t"
        "rjmp 9f\n"
        "2:\n\t"
        "ld r26, Z\n\t"
        "ldd r27, Z+1\n\t"
        "ldd r24, Z+%[offset]\n\t"
        "ldd r25, Z+%[offset]+1\n\t"
        "add r24, r26\n\t"
        "adc r25, r27\n\t"             // the byte's EEPROM address
        "ld r18, X+\n\t"
        "st Z, r26\n\t"
        "std Z+1, r27\n\t"
        "out %[earh], r25\n\t"
        "out %[earl], r24\n\t"
        "sbi %[eecr], %[eere]\n\t"
        "in r24, %[eedr]\n\t"
        "cp r18, r24\n\t"
        "breq 1b\n\t"                  // unchanged: the next byte
        "out %[eedr], r18\n\t"         // EEAR still addresses the byte
        "in r24, __SREG__\n\t"
        "cli\n\t"                      // EEPE must follow EEMPE within 4 cycles
        "sbi %[eecr], %[eempe]\n\t"
        "sbi %[eecr], %[eepe]\n\t"
        "out __SREG__, r24\n"
        "9:"
        :
        : [job] "i"(&g_job), [left] "n"(offsetof(Job, left)), [done] "n"(offsetof(Job, done)),
          [offset] "n"(offsetof(Job, offset)), [eecr] "n"(_SFR_IO_ADDR(EECR)), [eepe] "n"(EEPE),
          [eempe] "n"(EEMPE), [eere] "n"(EERE), [earh] "n"(_SFR_IO_ADDR(EEARH)),
          [earl] "n"(_SFR_IO_ADDR(EEARL)), [eedr] "n"(_SFR_IO_ADDR(EEDR))
        : "r18", "r24", "r25", "r26", "r27", "r30", "r31", "memory");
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
