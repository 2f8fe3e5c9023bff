#include "uart.hpp"

#include <avr/interrupt.h>
#include <avr/io.h>
#include <stddef.h>


namespace {
constexpr uint8_t kRxSize = 32;
constexpr uint8_t kTxSize = 128;  // powers of two
volatile uint8_t g_rx[kRxSize];
volatile uint8_t g_rx_head, g_rx_tail;
struct Tx {
    volatile uint8_t tail, head;
    volatile uint8_t buf[kTxSize];
} g_tx;
}  // namespace

namespace uart_detail {
volatile uint16_t g_rx_dropped;
uint16_t g_tx_dropped;  // main loop only: no interrupt queues bytes
}  // namespace uart_detail
using uart_detail::g_rx_dropped;
using uart_detail::g_tx_dropped;

namespace {

uint8_t tx_next(uint8_t i) { return uint8_t((i + 1) & (kTxSize - 1)); }
void tx_start() { UCSR0B = kUartUcsr0b | (1 << UDRIE0); }
}  // namespace

// The two interrupts are written in assembly: each saves only the registers it uses and SREG, where the
// compiler also saves r0 and r1 and more scratch registers (about 30 B less in all). They never use r1
// as zero (an interrupt can fall between a MUL and the compiler's clearing of r1).

// A full buffer drops the byte, but the reader must know where: the last free slot takes kUartLost
// instead of the byte, so a line that lost bytes is seen as such and is never run joined to the next.
// In C:
//   c = UDR0; room = (tail - head - 1) % 32;
//   if (room <= 1) { ++rx_dropped; if (room == 0) return;  /* full: the marker is already in the last slot */
//                    c = kUartLost; }
//   else if (c == kUartLost) c = 0x7F;  /* a NUL on the line is a bad character (DEL is one too), not a lost byte */
//   rx[head] = c; head = (head + 1) % 32;
ISR(USART_RX_vect, ISR_NAKED) {
    asm volatile(
        "push r24\n\t"
        "in r24, __SREG__\n\t"
        "push r24\n\t"
        "push r25\n\t"
        "push r30\n\t"
        "push r31\n\t"
        "lds r25, %[udr]\n\t"       // c
        "lds r30, %[head]\n\t"      // kept in r30 to the store (read once)
        "lds r31, %[tail]\n\t"
        "sub r31, r30\n\t"
        "subi r31, 1\n\t"
        "andi r31, %[mask]\n\t"     // room
        "cpi r31, 2\n\t"
        "brsh 2f\n\t"
        "lds r24, %[dropped]\n\t"   // r25 (c) is free here: the marker or nothing is stored
        "lds r25, %[dropped]+1\n\t"
        "adiw r24, 1\n\t"
        "sts %[dropped]+1, r25\n\t"
        "sts %[dropped], r24\n\t"
        "tst r31\n\t"
        "breq 9f\n\t"
        "ldi r25, %[lost]\n\t"
        "rjmp 3f\n"
        "2:\n\t"
        "cpi r25, %[lost]\n\t"
        "brne 3f\n\t"
        "ldi r25, 0x7F\n"
        "3:\n\t"
        "ldi r31, 0\n\t"
        "subi r30, lo8(-(%[buf]))\n\t"
        "sbci r31, hi8(-(%[buf]))\n\t"
        "st Z+, r25\n\t"
        "subi r30, lo8(%[buf])\n\t"  // head + 1 from Z's low byte (the size divides 256)
        "andi r30, %[mask]\n\t"
        "sts %[head], r30\n"
        "9:\n\t"
        "pop r31\n\t"
        "pop r30\n\t"
        "pop r25\n\t"
        "pop r24\n\t"
        "out __SREG__, r24\n\t"
        "pop r24\n\t"
        "reti" ::[udr] "n"(_SFR_MEM_ADDR(UDR0)),
        [head] "i"(&g_rx_head), [tail] "i"(&g_rx_tail), [buf] "i"(g_rx), [dropped] "i"(&g_rx_dropped),
        [mask] "n"(kRxSize - 1), [lost] "n"(uint8_t(kUartLost))
        : "memory");
}

// In C: if (tail == head) UCSR0B = kUartUcsr0b; else { UDR0 = tx[tail]; tail = (tail + 1) % 128; }
ISR(USART_UDRE_vect, ISR_NAKED) {
    asm volatile(
        "push r24\n\t"
        "in r24, __SREG__\n\t"
        "push r24\n\t"
        "push r30\n\t"
        "push r31\n\t"
        "lds r30, %[tail]\n\t"
        "lds r24, %[head]\n\t"
        "cp r30, r24\n\t"
        "brne 1f\n\t"
        "ldi r24, %[no_udrie]\n\t"  // empty: off until uart_put queues more
        "sts %[ucsrb], r24\n\t"
        "rjmp 2f\n"
        "1:\n\t"
        "ldi r31, 0\n\t"
        "subi r30, lo8(-(%[buf]))\n\t"
        "sbci r31, hi8(-(%[buf]))\n\t"
        "ld r24, Z+\n\t"
        "sts %[udr], r24\n\t"
        "subi r30, lo8(%[buf])\n\t"  // tail + 1 from Z's low byte (the size divides 256)
        "andi r30, %[mask]\n\t"
        "sts %[tail], r30\n"
        "2:\n\t"
        "pop r31\n\t"
        "pop r30\n\t"
        "pop r24\n\t"
        "out __SREG__, r24\n\t"
        "pop r24\n\t"
        "reti" ::[udr] "n"(_SFR_MEM_ADDR(UDR0)),
        [ucsrb] "n"(_SFR_MEM_ADDR(UCSR0B)), [no_udrie] "n"(kUartUcsr0b),
        [head] "i"(&g_tx.head), [tail] "i"(&g_tx.tail), [buf] "i"(g_tx.buf), [mask] "n"(kTxSize - 1)
        : "memory");
}

bool uart_get(char& c) {
    const uint8_t tail = g_rx_tail;
    if (tail == g_rx_head) return false;
    c = char(g_rx[tail]);
    g_rx_tail = uint8_t((tail + 1) & (kRxSize - 1));
    return true;
}

uint8_t uart_tx_free() { return uint8_t((g_tx.tail - g_tx.head - 1) & (kTxSize - 1)); }

// In assembly: the compiler takes Y for the buffer's pointer and saves it (8 B more). In C:
//   buf[head] = c;  // the slot at head is free even when the buffer is full (one is always kept free)
//   next = (head + 1) % 128; if (next == tail) ++dropped; else { head = next; tx_start(); }
__attribute__((noinline)) void uart_put(char c) {
    static_assert(offsetof(Tx, tail) == 0, "ld for the tail");
    register char r24 asm("r24") = c;  // the argument's register, free on the full path
    asm volatile(
        "ldi r30, lo8(%[tx])\n\t"
        "ldi r31, hi8(%[tx])\n\t"
        "ldd r26, Z+%[head]\n\t"
        "ldi r27, 0\n\t"
        "subi r26, lo8(-(%[buf]))\n\t"
        "sbci r27, hi8(-(%[buf]))\n\t"
        "st X+, %[c]\n\t"             // the byte first, then the head: the interrupt never sends it unwritten
        "subi r26, lo8(%[buf])\n\t"   // next, from X's low byte (the size divides 256)
        "andi r26, %[mask]\n\t"
        "ld r25, Z\n\t"
        "cp r26, r25\n\t"
        "breq 1f\n\t"
        "std Z+%[head], r26\n\t"
        "ldi r25, %[on]\n\t"          // tx_start()
        "sts %[ucsrb], r25\n\t"
        "rjmp 2f\n"
        "1:\n\t"
        "lds r24, %[dropped]\n\t"
        "lds r25, %[dropped]+1\n\t"
        "adiw r24, 1\n\t"
        "sts %[dropped]+1, r25\n\t"
        "sts %[dropped], r24\n"
        "2:"
        : [c] "+r"(r24)
        : [tx] "i"(&g_tx), [buf] "i"(g_tx.buf), [head] "n"(offsetof(Tx, head)),
          [dropped] "i"(&g_tx_dropped), [mask] "n"(kTxSize - 1),
          [ucsrb] "n"(_SFR_MEM_ADDR(UCSR0B)), [on] "n"(kUartUcsr0b | (1 << UDRIE0))
        : "r25", "r26", "r27", "r30", "r31", "memory");
}

// The bytes go into the free slots first and the head moves once at the end, so the UDRE interrupt
// never sees a byte not written yet, and a string that does not fit leaves nothing queued (what it wrote
// into free slots is never sent). The tail only moves on meanwhile, freeing more room.
bool uart_write(const char* s) {
    const uint8_t tail = g_tx.tail;
    uint8_t h = g_tx.head;
    for (; *s; ++s) {
        g_tx.buf[h] = uint8_t(*s);
        h = tx_next(h);
        if (h == tail) {
            ++g_tx_dropped;
            return false;
        }
    }
    g_tx.head = h;
    tx_start();
    return true;
}


