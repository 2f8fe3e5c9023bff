#include "bootloader.hpp"

#include <avr/interrupt.h>
#include <avr/pgmspace.h>
#include <avr/wdt.h>

#include "boot_layout.hpp"

bool bootloader_present() { return pgm_read_word(boot::kBootStart) != 0xFFFF; }

void bootloader_enter() {
    cli();
    reinterpret_cast<volatile boot::Handover*>(boot::kHandoverAddr)->marker = boot::kMarker;
    // off first: simavr 1.6 keeps the old timeout when the prescaler changes while the watchdog runs
    // (docs/simulation.md); on hardware either way works
    wdt_disable();
    wdt_enable(WDTO_60MS);
    sei();  // the UART keeps sending what is queued; the control loop stops here
    for (;;) {
    }
}
