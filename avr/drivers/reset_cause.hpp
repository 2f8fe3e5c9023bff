// The reset cause, read and decoded before anything else runs (.init3), then cleared; the watchdog is
// switched off there too (after a watchdog reset it stays on with the shortest timeout). When the
// bootloader ran first it has cleared MCUSR and hands the flags over in GPIOR0, with its own bits
// (bootloader/boot_layout.h).
#pragma once
#include <stdint.h>

// MCUSR bits PORF 0, EXTRF 1, BORF 2, WDRF 3; BOOT_REQUESTED 0x40, BOOT_UPLOADED 0x80 from the bootloader
uint8_t reset_flags();

#include "psapp/eeprom_layout.hpp"
// The reset cause as the kind of its event (EventKind::reset_power_on ... bootloader; none if no flag
// is set): the one decoding of the flags, for the event log and for `status`. (Not in GPIOR2, which
// would save 6 B: the shell keeps its job there.)
pscontrol::EventKind reset_kind();
