// Test image for the harness's LCD and buttons (tests/sim/test_lcd.cpp): the MiniMEXLE's HD44780 driven
// in 4-bit mode as the datasheet says (init by instruction, Figure 24; execution times waited, never
// the busy flag: R/W is tied low), the buttons read on the shared lines between LCD writes. Pins from
// avr/board/board_map.hpp. 38400 baud, U2X, 8N1. At boot: line 0 "lcd probe", line 1 "keys=0000",
// then "ok lcd_probe ready keys=0000" (the buttons read at boot, before the LCD is touched). Every 10 ms the buttons are read and line 1 shows them when they change.
//
//   lcd ROW TEXT     TEXT at the start of row 0 or 1                                     -> ok
//   keys             the buttons now, S1..S4, 1 = pressed                                 -> keys=0100
//   spam N TEXT      TEXT on row 0 N times, the buttons read between every two bytes      -> ok
//   fast             "FAST" on row 0 without waiting the execution times (a timing fault) -> ok
//   late TEXT        TEXT on row 0, each nibble put on D4..D7 after E rose (valid: the chip
//                    latches as E falls)                                                  -> ok
//   clear            clear display                                                        -> ok
//   cmd N            the instruction byte N (decimal)                                     -> ok
//   put TEXT         TEXT at the current address                                          -> ok
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdlib.h>
#include <string.h>
#include <util/delay.h>

#include "probe_uart.hpp"

#include "../../../avr/board/board_map.hpp"

using namespace probe;

namespace {

constexpr uint8_t kData = board::kLcdDataPortCMask, kRs = 1 << board::kLcdRsPortDBit, kE = 1 << board::kLcdEPortDBit;
volatile uint8_t g_ms = 0;



bool g_wait = true;  // false: no execution times waited ("fast")
bool g_late = false; // true: data after E rises ("late")

// One E pulse with a nibble on D4..D7: data first, then E high >= 230 ns, data latched as E falls.
void nibble(uint8_t n) {
    if (g_late) {
        PORTD |= kE;
        PORTC = uint8_t(PORTC & ~kData);  // something else first
    }
    PORTC = uint8_t((PORTC & ~kData) | ((n << board::kLcdDataPortCShift) & kData));
    DDRC |= kData;
    PORTD |= kE;
    _delay_us(1);
    PORTD &= uint8_t(~kE);
    _delay_us(1);
}
void lcd_byte(uint8_t b, bool data) {
    if (data) PORTD |= kRs;
    else PORTD &= uint8_t(~kRs);
    nibble(uint8_t(b >> 4));
    nibble(b & 0x0F);
    if (g_wait) _delay_us(50);  // 37 us
    if (g_wait && !data && b < 4) _delay_ms(2);  // clear, home: 1.52 ms
}
void lcd_text(uint8_t row, const char* s) {
    lcd_byte(uint8_t(0x80 | (row ? 0x40 : 0x00)), false);
    while (*s) lcd_byte(uint8_t(*s++), true);
}
void lcd_init() {
    DDRD |= kRs | kE;
    PORTD &= uint8_t(~(kRs | kE));
    _delay_ms(20);  // > 15 ms after power-on
    nibble(0x3);
    _delay_ms(5);   // > 4.1 ms
    nibble(0x3);
    _delay_us(150); // > 100 us
    nibble(0x3);
    _delay_us(50);
    nibble(0x2);    // 4-bit from here
    _delay_us(50);
    lcd_byte(0x28, false);  // 4-bit, 2 lines, 5x8
    lcd_byte(0x08, false);  // display off
    lcd_byte(0x01, false);  // clear
    lcd_byte(0x06, false);  // increment, no shift
    lcd_byte(0x0C, false);  // display on, no cursor
}

// The buttons: E low, PC0..PC3 inputs with pull-ups, settle, read (pressed = low).
uint8_t keys() {
    PORTD &= uint8_t(~kE);
    DDRC &= uint8_t(~kData);
    PORTC |= kData;
    _delay_us(board::kButtonSettleMicroseconds);
    const uint8_t pins = PINC;
    uint8_t k = 0;
    for (uint8_t i = 0; i < board::kButtonCount; ++i)
        if (!(pins & (1 << board::kButtonPortCBit[i]))) k |= uint8_t(1 << i);
    return k;
}
void keys_text(uint8_t k, char* out) {  // "keys=" + S1..S4
    memcpy(out, "keys=", 5);
    for (uint8_t i = 0; i < 4; ++i) out[5 + i] = (k >> i) & 1 ? '1' : '0';
    out[9] = 0;
}


void command(char* line) {
    char* p = line;
    char* cmd = word(p);
    if (!strcmp(cmd, "lcd")) {
        const uint8_t row = uint8_t(atoi(word(p)));
        lcd_text(row, p);
        puts_("ok");
    } else if (!strcmp(cmd, "keys")) {
        char t[10];
        keys_text(keys(), t);
        puts_(t);
    } else if (!strcmp(cmd, "spam")) {
        const int n = atoi(word(p));
        for (int i = 0; i < n; ++i) {
            lcd_byte(0x80, false);
            for (const char* s = p; *s; ++s) {
                keys();
                lcd_byte(uint8_t(*s), true);
            }
        }
        puts_("ok");
    } else if (!strcmp(cmd, "fast")) {
        g_wait = false;
        lcd_text(0, "FAST");
        g_wait = true;
        puts_("ok");
    } else if (!strcmp(cmd, "late")) {
        g_late = true;
        lcd_text(0, p);
        g_late = false;
        puts_("ok");
    } else if (!strcmp(cmd, "cmd")) {
        lcd_byte(uint8_t(atoi(word(p))), false);
        puts_("ok");
    } else if (!strcmp(cmd, "put")) {
        while (*p) lcd_byte(uint8_t(*p++), true);
        puts_("ok");
    } else if (!strcmp(cmd, "clear")) {
        lcd_byte(0x01, false);
        puts_("ok");
    } else {
        puts_("err unknown command");
    }
    puts_("\r\n");
}

}  // namespace

ISR(TIMER0_COMPA_vect) { ++g_ms; }

int main() {
    probe::uart_init();
    TCCR0A = 1 << WGM01;  // CTC, /64, 125 counts: 1 ms (the mode before OCR0A: simavr warns otherwise)
    TCCR0B = (1 << CS01) | (1 << CS00);
    OCR0A = 124;
    TIMSK0 = 1 << OCIE0A;
    sei();
    char boot_keys[10];
    keys_text(keys(), boot_keys);
    lcd_init();
    lcd_text(0, "lcd probe");
    char shown_text[10];
    uint8_t shown = 0;
    keys_text(shown, shown_text);
    lcd_text(1, shown_text);
    puts_("ok lcd_probe ready ");
    puts_(boot_keys);
    puts_("\r\n");
    char line[64];
    uint8_t n = 0, last_scan = g_ms;
    set_sleep_mode(SLEEP_MODE_IDLE);
    for (;;) {
        char c;
        while (get(c)) {
            if (c == '\r') continue;
            if (c == '\n') {
                line[n] = 0;
                if (n) command(line);
                n = 0;
            } else if (n < sizeof line - 1) {
                line[n++] = c;
            }
        }
        if (uint8_t(g_ms - last_scan) >= 10) {
            last_scan = g_ms;
            const uint8_t k = keys();
            if (k != shown) {
                shown = k;
                keys_text(k, shown_text);
                lcd_text(1, shown_text);
            }
        }
        sleep_mode();
    }
}
