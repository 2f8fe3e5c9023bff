// One-bit state shared by the interrupts and the main loop, kept in GPIOR0: SBI/CBI/SBIS/SBIC reach it
// in one 2-byte instruction and atomically (a flag in RAM costs 4-byte LDS/STS, and changing it from the
// main loop would need interrupts off). GPIOR0 carries the bootloader's hand-over only until .init3,
// where reset_cause.cpp reads and clears it.
#pragma once
#include <avr/io.h>
#include <stdint.h>

namespace flags {
constexpr uint8_t kSampleReady = 0;  // sampler: a reading waits for the main loop (set by the ADC interrupt)
constexpr uint8_t kReadPot = 1;      // sampler: each sample also converts the potentiometer
constexpr uint8_t kStepFresh = 2;    // control: the last step is not taken yet (main loop only)
constexpr uint8_t kLineReady = 3;    // shell: a whole line waits to be answered (main loop only)

inline bool test(uint8_t bit) { return GPIOR0 & (1 << bit); }
inline void set(uint8_t bit) { GPIOR0 |= uint8_t(1 << bit); }
inline void clear(uint8_t bit) { GPIOR0 &= uint8_t(~(1 << bit)); }
inline void put(uint8_t bit, bool on) {
    if (on) set(bit);
    else clear(bit);
}
}  // namespace flags
