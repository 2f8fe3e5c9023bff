// Host stand-in for avr-libc's <avr/pgmspace.h>: flash is ordinary memory on the host.
#pragma once
#include <stdint.h>

#define PROGMEM
#define PSTR(s) (s)
#define pgm_read_byte(p) (*reinterpret_cast<const uint8_t*>(p))
