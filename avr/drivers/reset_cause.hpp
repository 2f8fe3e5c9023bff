// The reset cause, read from MCUSR before anything else runs (.init3), then cleared; the watchdog is
// switched off there too (after a watchdog reset it stays on with the shortest timeout). A bootloader
// that runs first hands MCUSR over in GPIOR0 instead (docs/bootloader.md).
#pragma once
#include <stdint.h>

uint8_t reset_flags();  // MCUSR bits: PORF 0, EXTRF 1, BORF 2, WDRF 3
