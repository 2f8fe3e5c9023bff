// Host stand-in for avr-libc's <avr/io.h>, for the host build of avr/app/shell.cpp (tests/fuzz/fuzz_shell):
// the general-purpose I/O registers the shell keeps its flags and job in, as plain bytes.
#pragma once
#include <stdint.h>

extern uint8_t GPIOR0, GPIOR1, GPIOR2;
// uart.hpp's kUartUcsr0b (the bits' positions on the ATmega88)
#define RXCIE0 7
#define RXEN0 4
#define TXEN0 3
