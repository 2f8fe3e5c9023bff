#include "lcd.hpp"

#include <avr/io.h>

#include "../board/board_map.hpp"

namespace {
constexpr uint8_t kData = board::kLcdDataPortCMask;
constexpr uint8_t kRs = 1 << board::kLcdRsPortDBit, kE = 1 << board::kLcdEPortDBit;
static_assert(board::kLcdDataPortCShift == 0 && kData == 0x0F, "D4..D7 are PC0..PC3: a nibble as it is");
// Port C is the LCD's and the buttons' alone (PC4, PC5: the ADC's inputs, never outputs or pulled up;
// PC6: RESET), so PORTC and DDRC are written whole (OUT), not read, changed and written back.
}  // namespace

void lcd_init() {
    DDRD |= kRs;  // two SBIs (4 B), not IN, ORI, OUT (6 B)
    DDRD |= kE;
    PORTC = kData;  // inputs (DDRC is 0 after reset) with pull-ups
}

void lcd_nibble(uint8_t n) {
    PORTC = uint8_t(n & kData);  // (the mask here once, not at each caller)
    DDRC = kData;
    PORTD |= kE;
    // E high >= 450 ns: 4 cycles at 8 MHz with the CBI's own (tEH; the data set up long before)
    asm volatile("rjmp .+0\n\tnop");  // (3 cycles in 4 B: RJMP to the next instruction takes 2)
    PORTD &= uint8_t(~kE);
    // the data lines back to inputs with pull-ups (the buttons' idle level; the LCD ignores them while E
    // is low), also between a byte's nibbles
    DDRC = 0;
    PORTC = kData;
}

void lcd_write(uint8_t b, bool data) {
    PORTD &= uint8_t(~kRs);  // (low, then high for a character: 4 B smaller; E is low, RS is not read)
    if (data) PORTD |= kRs;
    lcd_nibble(__builtin_avr_swap(b));  // high nibble first
    lcd_nibble(b);  // E's cycle (>= 1 us from rise to rise) is the nibble's code in between
}
