// pscontrol application firmware for the MiniMEXLE (ATmega88, 8 MHz): the PS controller (or one of
// Bengtsson's laws) holding the RC voltage, with the UART shell, data lines, the EEPROM parameter store
// and the event log. Architecture and timing: docs/firmware.md.
#include <avr/interrupt.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>
#include <avr/wdt.h>

#include "../drivers/adc.hpp"
#include "boot_layout.h"
#include "../drivers/pwm.hpp"
#include "../drivers/reset_cause.hpp"
#include "../drivers/tick.hpp"
#include "../drivers/uart.hpp"
#include "control.hpp"
#include "event_log.hpp"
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

// The stored parameters, or the documented defaults (with an event saying why).
ParamSet boot_params() {
    ParamSet p;
    StoreState st;
    if (store_load(p, st)) {
        if (st.slot[0] != RecordStatus::ok && st.slot[0] != RecordStatus::blank)
            event(EventKind::eeprom_corrupt, 1);
        if (st.slot[1] != RecordStatus::ok && st.slot[1] != RecordStatus::blank)
            event(EventKind::eeprom_corrupt, 2);
        return p;
    }
    default_params(p);
    const bool blank = st.slot[0] == RecordStatus::blank && st.slot[1] == RecordStatus::blank;
    if (blank)
        event(EventKind::eeprom_blank);
    else
        event(EventKind::eeprom_corrupt, uint8_t((st.slot[0] != RecordStatus::blank) | (st.slot[1] != RecordStatus::blank) << 1));
    return p;
}

}  // namespace

int main() {
    uart_init();
    pwm_init();
    adc_init();
    events_init();
    log_reset_cause();
    control_init(boot_params());
    shell_init();  // queues "ok pscontrol ... ready"
    tick_init();
    wdt_enable(WDTO_250MS);
    sei();
    set_sleep_mode(SLEEP_MODE_IDLE);
    for (;;) {
        wdt_reset();
        shell_service();
        control_service();
        events_service();
        // Idle until the next interrupt (tick, ADC, UART); the tick wakes us at least every millisecond.
        cli();
        sleep_enable();
        sei();  // the instruction after sei runs before any interrupt: no wake-up is lost
        sleep_cpu();
        sleep_disable();
    }
}
