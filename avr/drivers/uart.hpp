// UART0, 38400 8N1 (U2X, UBRR = 25: 0.2 % error at 8 MHz), interrupt driven both ways. Nothing here ever
// blocks: a full RX buffer drops the byte (uart_get then returns kUartLost where bytes went missing), a
// full TX buffer refuses it, and both are counted. The calls other than uart_init are for the main loop
// (interrupts on).
#pragma once
#include <avr/io.h>
#include <stdint.h>

// Configured by drivers_setup() (setup.hpp). UCSR0B is only ever written whole (one STS, no read
// first): this, with UDRIE0 while bytes wait to be sent.
constexpr uint8_t kUartUcsr0b = (1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0);
constexpr char kUartLost = 0;       // from uart_get: one or more received bytes were dropped here
bool uart_get(char& c);             // false: nothing received
void uart_put(char c);              // dropped (and counted) if the TX buffer is full
uint8_t uart_tx_free();             // bytes that fit in the TX buffer now
bool uart_write(const char* s);     // all or nothing: false (and nothing queued) if it does not fit

// The two loss counters `status` reports (drop=), read there by address (shell.cpp's kDropCounters: one
// read for all its counters, not a case each): bytes the receive interrupt could not store, and bytes
// the TX buffer refused. The first is written by the interrupt: read it with interrupts off.
namespace uart_detail {
extern volatile uint16_t g_rx_dropped;
extern uint16_t g_tx_dropped;
}  // namespace uart_detail
