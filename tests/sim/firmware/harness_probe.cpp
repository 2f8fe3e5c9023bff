// Test image for the simavr harness (tests/sim): a few UART commands that exercise the PWM pin, the
// ADC, the EEPROM, the reset causes and the stack, so the harness can be checked against physics and
// the datasheet before (and independently of) the application firmware. 38400 baud, U2X, 8N1.
//
//   boot banner           "boot mcusr=XX boots=N"   (N: an EEPROM byte at 0 counted up every boot)
//   pwm CS OCR            Timer1 fast PWM 10-bit (mode 7), clock select CS, duty (OCR1A+1)/1024  -> ok
//   pwm off               OC1A disconnected, PB1 low                                              -> ok
//   pwm14                 Timer1 mode 14 (simavr 1.6 freezes its duty): for the --strict check   -> ok
//   adc CH                one conversion on channel CH                                           -> adc=CODE
//   echo TEXT             -> ok TEXT (upper case)
//   set NAME VALUE        kr, ti, td, tv, eps, w, m, algo -> ok; anything else -> err unknown parameter
//   ee ADDR VAL | eer ADDR | eeblock ADDR N VAL                                                  -> ok | ee=V
//   deep N                recursion N deep, 16 bytes of stack per level                          -> ok
//   hang                  watchdog 15 ms, then an endless loop (a watchdog reset follows)
#include <avr/eeprom.h>
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <avr/wdt.h>
#include <stdlib.h>
#include <string.h>

#include "probe_uart.hpp"

using namespace probe;

namespace {

uint8_t g_mcusr __attribute__((section(".noinit")));
volatile uint16_t g_ocr = 511;

void put_u(unsigned v) {
    char b[8];
    utoa(v, b, 10);
    puts_(b);
}
void put_hex(uint8_t v) {
    const char* d = "0123456789abcdef";
    put(d[v >> 4]);
    put(d[v & 15]);
}
void endl() { puts_("\r\n"); }


uint8_t deep(uint8_t n) {
    volatile uint8_t pad[14];
    pad[0] = n;
    if (n == 0) return pad[0];
    return uint8_t(deep(uint8_t(n - 1)) + pad[0]);
}

void pwm(uint8_t cs, uint16_t ocr) {
    g_ocr = ocr;
    DDRB |= 1 << PB1;
    TCCR1A = (1 << COM1A1) | (1 << WGM11) | (1 << WGM10);
    TCCR1B = (1 << WGM12) | (cs & 7);
    // OCR1A itself is written by the overflow interrupt only (as the firmware does)
    TIMSK1 = 1 << TOIE1;
}


void command(char* line) {
    char* p = line;
    char* cmd = word(p);
    if (!strcmp(cmd, "pwm")) {
        char* a = word(p);
        if (!strcmp(a, "off")) {
            TCCR1A = 0;
            TCCR1B = 0;
            PORTB &= uint8_t(~(1 << PB1));
        } else {
            pwm(uint8_t(atoi(a)), uint16_t(atoi(word(p))));
        }
        puts_("ok");
    } else if (!strcmp(cmd, "pwm14")) {
        DDRB |= 1 << PB1;
        ICR1 = 1023;
        OCR1A = 255;
        TCCR1A = (1 << COM1A1) | (1 << WGM11);
        TCCR1B = (1 << WGM13) | (1 << WGM12) | (1 << CS10);
        puts_("ok");
    } else if (!strcmp(cmd, "adc")) {
        ADMUX = uint8_t((1 << REFS0) | (atoi(word(p)) & 7));
        ADCSRA = (1 << ADEN) | (1 << ADPS2) | (1 << ADPS1) | (1 << ADPS0) | (1 << ADSC);
        while (ADCSRA & (1 << ADSC)) {
        }
        puts_("adc=");
        put_u(ADC);
    } else if (!strcmp(cmd, "echo")) {
        puts_("ok ");
        for (char* c = p; *c; ++c) put(char(*c >= 'a' && *c <= 'z' ? *c - 32 : *c));
    } else if (!strcmp(cmd, "set")) {
        const char* name = word(p);
        static const char* const known[] = {"kr", "ti", "td", "tv", "eps", "w", "m", "algo"};
        bool ok = false;
        for (const char* k : known) ok = ok || !strcmp(k, name);
        puts_(ok ? "ok" : "err unknown parameter");
    } else if (!strcmp(cmd, "ee")) {
        uint16_t a = uint16_t(atoi(word(p)));
        eeprom_write_byte(reinterpret_cast<uint8_t*>(a), uint8_t(atoi(word(p))));
        puts_("ok");
    } else if (!strcmp(cmd, "eer")) {
        puts_("ee=");
        put_u(eeprom_read_byte(reinterpret_cast<uint8_t*>(atoi(word(p)))));
    } else if (!strcmp(cmd, "eeblock")) {
        uint16_t a = uint16_t(atoi(word(p)));
        uint16_t n = uint16_t(atoi(word(p)));
        uint8_t v = uint8_t(atoi(word(p)));
        for (uint16_t i = 0; i < n; ++i) eeprom_write_byte(reinterpret_cast<uint8_t*>(a + i), v);
        puts_("ok");
    } else if (!strcmp(cmd, "deep")) {
        deep(uint8_t(atoi(word(p))));
        puts_("ok");
    } else if (!strcmp(cmd, "hang")) {
        wdt_enable(WDTO_15MS);
        for (;;) {
        }
    } else {
        puts_("err unknown command");
    }
    endl();
}

}  // namespace


ISR(TIMER1_OVF_vect) {
    const uint16_t v = g_ocr;
    OCR1A = v ^ 1;  // simavr 1.6 ignores a high-byte-only change: write twice (harmless on hardware)
    OCR1A = v;
}

int main() {
    g_mcusr = MCUSR;
    MCUSR = 0;
    wdt_disable();
    probe::uart_init();
    const uint8_t boots = uint8_t(eeprom_read_byte(reinterpret_cast<uint8_t*>(0)) + 1);
    eeprom_write_byte(reinterpret_cast<uint8_t*>(0), boots);
    sei();
    puts_("boot mcusr=");
    put_hex(g_mcusr);
    puts_(" boots=");
    put_u(boots);
    endl();
    char line[64];
    uint8_t n = 0;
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
        sleep_mode();
    }
}
