#include "buttons.hpp"

#include <avr/io.h>

#include "../board/board_map.hpp"

namespace {
// in readings (8 ms apart): the first repeat after 0.5 s, then every 0.1 s
constexpr uint8_t kFirstRepeat = 62, kRepeat = 13;
constexpr uint8_t kRepeating = kMinus | kPlus;
static_assert(board::kButtonPortCBit[0] == 0 && board::kButtonPortCBit[3] == 3, "S1..S4 = PC0..PC3: the bits as they are");

struct Buttons {
    uint8_t raw;      // the last reading
    uint8_t stable;   // the debounced state
    uint8_t held;     // readings since the last press or repeat of a held MINUS/PLUS
    uint8_t repeats;  // up to 24
} g_b;
}  // namespace

uint8_t buttons_step() {
    Buttons* bp = &g_b;
    asm("" : "+r"(bp));  // by displacement from one pointer (LDD/STD, 2 B), not LDS/STS (4 B)
    Buttons& b = *bp;
    // the lines have been inputs with pull-ups since the last LCD write (>= 1 ms: settled)
    const uint8_t raw = uint8_t(~PINC & board::kLcdDataPortCMask);
    const uint8_t last = b.raw;
    b.raw = raw;
    if (raw == last && raw != b.stable) {  // two readings alike: debounced (stable 8..16 ms)
        const uint8_t pressed = uint8_t(raw & ~b.stable);
        b.stable = raw;
        b.held = 0;
        b.repeats = 0;
        return pressed;
    }
    if ((b.stable & kRepeating) && ++b.held == kFirstRepeat) {
        b.held = kFirstRepeat - kRepeat;
        if (b.repeats < 24) ++b.repeats;  // 24 >> 3 = 3: the largest step
        return uint8_t(b.stable & kRepeating);
    }
    return 0;
}

uint8_t buttons_repeats() { return g_b.repeats; }
