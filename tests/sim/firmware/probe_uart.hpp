// The UART of the harness's probe images (harness_probe.cpp, lcd_probe.cpp): 38400 baud, U2X, 8N1, a
// 64-byte receive ring filled by the RX interrupt, blocking sends, and a word splitter for their
// command lines. Included by exactly one source file per image (it defines the RX interrupt).
#pragma once
#include <avr/interrupt.h>
#include <avr/io.h>
#include <stdint.h>

namespace probe {

volatile char g_rx[64];  // (C++14: no inline variables; one includer per image)
volatile uint8_t g_rx_head = 0, g_rx_tail = 0;

inline void uart_init() {
    // U2X and the frame format before UBRR: simavr 1.6 takes the baud timing at the UBRR0L write
    UCSR0A = 1 << U2X0;
    UCSR0C = (1 << UCSZ01) | (1 << UCSZ00);
    UBRR0H = 0;
    UBRR0L = 25;
    UCSR0B = (1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0);
}

inline void put(char c) {
    while (!(UCSR0A & (1 << UDRE0))) {
    }
    UDR0 = c;
}
inline void puts_(const char* s) {
    while (*s) put(*s++);
}

// The next received character, if any.
inline bool get(char& c) {
    bool got = false;
    cli();
    if (g_rx_tail != g_rx_head) {
        c = g_rx[g_rx_tail];
        g_rx_tail = uint8_t((g_rx_tail + 1) % sizeof g_rx);
        got = true;
    }
    sei();
    return got;
}

// The next space-separated word of p (NUL-terminated in place); p moves past it.
inline char* word(char*& p) {
    while (*p == ' ') ++p;
    char* w = p;
    while (*p && *p != ' ') ++p;
    if (*p) *p++ = 0;
    return w;
}

}  // namespace probe

ISR(USART_RX_vect) {
    const char c = UDR0;
    const uint8_t next = uint8_t((probe::g_rx_head + 1) % sizeof probe::g_rx);
    if (next != probe::g_rx_tail) {
        probe::g_rx[probe::g_rx_head] = c;
        probe::g_rx_head = next;
    }
}
