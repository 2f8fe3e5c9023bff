#include "reset_cause.hpp"

#include <avr/io.h>
#include <avr/wdt.h>

#include "boot_layout.h"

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

pscontrol::EventKind reset_kind() {
    using pscontrol::EventKind;
    const uint8_t f = g_flags;
    // a reset we asked for is no fault; of the MCUSR flags the datasheet's order (power-on sets them all)
    return f & BOOT_REQUESTED ? EventKind::bootloader
           : f & 0x01         ? EventKind::reset_power_on
           : f & 0x04         ? EventKind::reset_brown_out
           : f & 0x02         ? EventKind::reset_external
           : f & 0x08         ? EventKind::reset_watchdog
                              : EventKind::none;
}
