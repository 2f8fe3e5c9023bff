#include "uart.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <string.h>
#include <util/atomic.h>

#include "../board/board_map.hpp"

static_assert(board::kCpuHz / 8 / board::kUartBaud - 1 == 25, "UBRR = 25 for 38400 baud with U2X");

namespace {
constexpr uint8_t kRxSize = 32;
constexpr uint8_t kTxSize = 128;  // powers of two
volatile uint8_t g_rx[kRxSize], g_tx[kTxSize];
volatile uint8_t g_rx_head, g_rx_tail, g_tx_head, g_tx_tail;
volatile uint16_t g_rx_dropped, g_tx_dropped;
}  // namespace

void uart_init() {
    // U2X and the frame format before UBRR0L: simavr 1.6 takes the baud timing at the UBRR0L write
    // (the order is harmless on hardware)
    UCSR0A = 1 << U2X0;
    UCSR0C = (1 << UCSZ01) | (1 << UCSZ00);
    UBRR0H = 0;
    UBRR0L = 25;
    UCSR0B = (1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0);  // TXEN is never cleared again
}

// A full buffer drops the byte, but the reader must know where: the last free slot takes kUartLost
// instead of the byte, so a line that lost bytes is seen as such and is never run joined to the next.
ISR(USART_RX_vect) {
    uint8_t c = UDR0;
    const uint8_t next = uint8_t((g_rx_head + 1) & (kRxSize - 1));
    if (next == g_rx_tail) {  // full: the marker is already in the last slot
        ++g_rx_dropped;
        return;
    }
    if (uint8_t((next + 1) & (kRxSize - 1)) == g_rx_tail) {
        ++g_rx_dropped;
        c = uint8_t(kUartLost);
    } else if (c == uint8_t(kUartLost)) {
        c = 0x7F;  // a NUL on the line is a bad character (DEL is one too), not a lost byte
    }
    g_rx[g_rx_head] = c;
    g_rx_head = next;
}

ISR(USART_UDRE_vect) {
    if (g_tx_tail == g_tx_head) {
        UCSR0B &= uint8_t(~(1 << UDRIE0));
        return;
    }
    UDR0 = g_tx[g_tx_tail];
    g_tx_tail = uint8_t((g_tx_tail + 1) & (kTxSize - 1));
}

bool uart_get(char& c) {
    if (g_rx_tail == g_rx_head) return false;
    c = char(g_rx[g_rx_tail]);
    g_rx_tail = uint8_t((g_rx_tail + 1) & (kRxSize - 1));
    return true;
}

uint8_t uart_tx_free() { return uint8_t((g_tx_tail - g_tx_head - 1) & (kTxSize - 1)); }

bool uart_put(char c) {
    const uint8_t next = uint8_t((g_tx_head + 1) & (kTxSize - 1));
    if (next == g_tx_tail) {
        ++g_tx_dropped;
        return false;
    }
    g_tx[g_tx_head] = uint8_t(c);
    g_tx_head = next;
    UCSR0B |= 1 << UDRIE0;
    return true;
}

bool uart_write(const char* s) {
    if (strlen(s) > uart_tx_free()) {
        ++g_tx_dropped;
        return false;
    }
    // the bytes first, then the head once: the UDRE interrupt never sees a byte not written yet
    uint8_t h = g_tx_head;
    for (; *s; ++s, h = uint8_t((h + 1) & (kTxSize - 1))) g_tx[h] = uint8_t(*s);
    g_tx_head = h;
    UCSR0B |= 1 << UDRIE0;
    return true;
}

bool uart_write_P(const char* s) {
    if (strlen_P(s) > uart_tx_free()) {
        ++g_tx_dropped;
        return false;
    }
    for (char c; (c = char(pgm_read_byte(s))) != 0; ++s) uart_put(c);
    return true;
}

uint16_t uart_rx_dropped() {
    uint16_t v;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { v = g_rx_dropped; }
    return v;
}

uint16_t uart_tx_dropped() {
    uint16_t v;
    ATOMIC_BLOCK(ATOMIC_RESTORESTATE) { v = g_tx_dropped; }
    return v;
}
