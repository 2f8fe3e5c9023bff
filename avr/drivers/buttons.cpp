#include "buttons.hpp"

#include <avr/io.h>

#include "../board/board_map.hpp"

namespace {
constexpr uint8_t kStableMs = 20;
constexpr uint16_t kFirstRepeatMs = 500, kRepeatMs = 100;
constexpr uint8_t kRepeating = kMinus | kPlus;
static_assert(board::kButtonPortCBit[0] == 0 && board::kButtonPortCBit[3] == 3, "S1..S4 = PC0..PC3: the bits as they are");

struct Buttons {
    uint8_t raw;     // the last reading
    uint8_t stable;  // the debounced state
    uint8_t same;    // steps the reading has not changed, up to kStableMs
    uint8_t repeats;
    uint16_t held;   // steps since the last press or repeat of a held MINUS/PLUS
} g_b;
}  // namespace

uint8_t buttons_step() {
    Buttons& b = g_b;
    // the lines have been inputs with pull-ups since the last LCD write (>= 1 ms: settled)
    const uint8_t raw = uint8_t(~PINC & board::kLcdDataPortCMask);
    if (raw != b.raw) {
        b.raw = raw;
        b.same = 0;
    } else if (b.same < kStableMs && ++b.same == kStableMs) {
        const uint8_t pressed = uint8_t(raw & ~b.stable);
        b.stable = raw;
        b.held = 0;
        b.repeats = 0;
        return pressed;
    }
    if ((b.stable & kRepeating) && ++b.held == kFirstRepeatMs) {
        b.held = kFirstRepeatMs - kRepeatMs;
        if (uint8_t(b.repeats + 1)) ++b.repeats;  // stops at 255 (no wrap to a slow step)
        return uint8_t(b.stable & kRepeating);
    }
    return 0;
}

uint8_t buttons_repeats() { return g_b.repeats; }
