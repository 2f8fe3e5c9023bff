// pscontrol application firmware for the MiniMEXLE (ATmega88, 8 MHz): the PS controller (or one of
// Bengtsson's laws) holding the RC voltage, with the UART shell, data lines, the EEPROM parameter store
// and the event log. Architecture and timing: docs/firmware.md.
#include <avr/interrupt.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>

#include "../drivers/adc.hpp"
#include "../drivers/flags.hpp"
#include "boot_layout.h"
#include "../drivers/pwm.hpp"
#include "../drivers/reset_cause.hpp"
#include "../drivers/setup.hpp"
#include "../drivers/tick.hpp"
#include "../drivers/uart.hpp"
#include "../drivers/watchdog.hpp"
#include "control.hpp"
#include "ee_writer.hpp"
#include "event_log.hpp"
#if PSC_PANEL
#include "panel.hpp"
#endif
#include "shell.hpp"
#include "store.hpp"
#include "text.hpp"
#include "version.hpp"

using namespace pscontrol;

namespace {

void log_reset_cause() {
    const EventKind k = reset_kind();
    if (k != EventKind::none) event(k);
    if (reset_flags() & BOOT_UPLOADED) event(EventKind::upgraded);
}

// The stored parameters, or the documented defaults (with an event saying why). A slot that is neither
// valid nor blank (a torn save, an older layout, garbage) is reported even when the other one loads.
ParamSet boot_params() {
    ParamSet p;
    StoreState st;
    const bool loaded = store_load(p, st);
    const uint8_t bad = st.bad;
    // one call: eeprom_blank's argument is 0 (bad is 0 then)
    if (bad || !loaded) event(bad ? EventKind::eeprom_corrupt : EventKind::eeprom_blank, bad);
    if (!loaded) default_params(p);
    return p;
}

}  // namespace

// OS_main: nothing called main, so it saves no registers. In .init9: the start-up code runs on into it
// (app_startup.S; nothing calls it, so `used` keeps it from LTO; it never returns).
__attribute__((OS_main, used, section(".init9"))) int main() {
    drivers_setup();  // UART, PWM, ADC, tick, sleep mode
    events_init();
    log_reset_cause();
    control_init(boot_params());
    shell_init();  // queues "ok pscontrol ... ready"
#if PSC_PANEL
    panel_init();
#endif
    watchdog_set(watchdog_reset_after(WDTO_250MS));  // a hung main loop resets the chip
    sei();
    for (;;) {
        wdt_reset();
        control_service();
        shell_service();  // after control: a new step's data line goes out in the same pass
        events_service();
#if PSC_PANEL
        panel_service();  // a step of the LCD and buttons (<= one number printed) per pass
#endif
        ee_service();  // a byte of the store's or the event log's EEPROM write
        // Idle until the next interrupt (tick, ADC, UART); the tick wakes us at least every millisecond.
#if PSC_PANEL
        // Not when a sample came while the pass ran: the panel's step makes the pass after the sampling
        // tick long enough to meet the conversion's end, whose control step would then wait for the next
        // tick (measured: 0.5 ms on average, bench_firmware). SEI's next instruction runs before any
        // interrupt: none can come between the test and the sleep unseen.
        cli();
        if (flags::test(flags::kSampleReady)) sei();
        else asm volatile("sei\n\tsleep" ::: "memory");
#else
        // Nothing is tested before: work that an interrupt brings while the pass runs waits <= 1 ms.
        sleep_cpu();
#endif
    }
}
