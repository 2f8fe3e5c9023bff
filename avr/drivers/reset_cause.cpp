#include "reset_cause.hpp"

#include <avr/io.h>

#include "boot_layout.h"
#include "watchdog.hpp"

using pscontrol::EventKind;

namespace {
uint8_t g_flags __attribute__((section(".noinit")));
EventKind g_kind __attribute__((section(".noinit")));  // not GPIOR2: the shell keeps its job there

// A reset we asked for is no fault; of the MCUSR flags the datasheet's order (power-on sets them all).
// Lowest priority first, each later flag overriding: SBRC/LDI pairs, no branches (in assembler: the
// compiler branches around the first pair, 4 B more).
EventKind decode(uint8_t f) {
    uint8_t k;
    asm("ldi  %[k], %[none]\n\t"
        "sbrc %[f], 3\n\t"
        "ldi  %[k], %[wdt]\n\t"
        "sbrc %[f], 1\n\t"
        "ldi  %[k], %[ext]\n\t"
        "sbrc %[f], 2\n\t"
        "ldi  %[k], %[bor]\n\t"
        "sbrc %[f], 0\n\t"
        "ldi  %[k], %[por]\n\t"
        "sbrc %[f], %[boot]\n\t"
        "ldi  %[k], %[bl]"
        : [k] "=&d"(k)
        : [f] "r"(f), [none] "n"(uint8_t(EventKind::none)), [wdt] "n"(uint8_t(EventKind::reset_watchdog)),
          [ext] "n"(uint8_t(EventKind::reset_external)), [bor] "n"(uint8_t(EventKind::reset_brown_out)),
          [por] "n"(uint8_t(EventKind::reset_power_on)), [boot] "n"(__builtin_ctz(BOOT_REQUESTED)),
          [bl] "n"(uint8_t(EventKind::bootloader)));
    return EventKind(k);
}
static_assert((BOOT_REQUESTED & (BOOT_REQUESTED - 1)) == 0, "one bit");
}  // namespace

extern "C" void read_reset_cause() __attribute__((naked, used, section(".init3")));
extern "C" void read_reset_cause() {
    // Either MCUSR or GPIOR0 holds the flags: a hardware reset sets a flag in MCUSR and clears GPIOR0,
    // and the bootloader, when it ran, has cleared MCUSR and set GPIOR0. ORed: no branch (2 B)
    const uint8_t f = uint8_t(MCUSR | GPIOR0);
    MCUSR = 0;
    GPIOR0 = 0;  // from here on it holds the application's flags (drivers/flags.hpp)
    watchdog_set(kWatchdogOff);
    g_flags = f;
    g_kind = decode(f);
}

uint8_t reset_flags() { return g_flags; }
EventKind reset_kind() { return g_kind; }
