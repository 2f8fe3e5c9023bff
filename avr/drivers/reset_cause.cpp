#include "reset_cause.hpp"

#include <avr/io.h>
#include <avr/wdt.h>

namespace {
uint8_t g_flags __attribute__((section(".noinit")));
}

extern "C" void read_reset_cause() __attribute__((naked, used, section(".init3")));
extern "C" void read_reset_cause() {
    // MCUSR is never 0 after a hardware reset unless the bootloader cleared it (then GPIOR0 holds the flags)
    g_flags = MCUSR ? MCUSR : GPIOR0;
    MCUSR = 0;
    wdt_disable();
}

uint8_t reset_flags() { return g_flags; }
