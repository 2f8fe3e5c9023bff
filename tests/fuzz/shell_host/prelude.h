// Force-included into the host build of avr/app/shell.cpp (tests/fuzz/CMakeLists.txt): the chip the
// version string names, and avr-gcc's one builtin the shell uses (SWAP: the nibbles of a byte exchanged).
#pragma once
#define __AVR_ATmega88__ 1
#define __builtin_avr_swap(x) uint8_t((uint8_t(x) << 4) | (uint8_t(x) >> 4))
