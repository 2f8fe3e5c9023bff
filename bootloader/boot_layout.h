/* The one description of the boot section, the application's validity record and the hand-over between
 * the application and the bootloader (psboot). Plain preprocessor definitions, so that the bootloader
 * (assembler) and the application (C++, through boot_layout.hpp) read the same numbers. They follow from
 * avr-libc's device header (FLASHEND, SPM_PAGESIZE, RAMSTART, _VECTORS_SIZE) and PSC_BOOT_BYTES, which
 * CMake passes; the device-independent words of the record and the image descriptor are in boot_format.h.
 * docs/bootloader.md draws the map. */
#ifndef PSC_BOOT_LAYOUT_H
#define PSC_BOOT_LAYOUT_H
#include <avr/io.h>

#include "boot_format.h"

#ifndef PSC_BOOT_BYTES
#define PSC_BOOT_BYTES 1024 /* BOOTSZ = 512 words */
#endif

/* FLASHEND - bytes + 1, not FLASHEND + 1 - bytes: 0x7FFF + 1 overflows the 16-bit int of avr-gcc */
#define BOOT_START (FLASHEND - PSC_BOOT_BYTES + 1) /* 0x1C00 (ATmega88), 0x3C00 (ATmega168), 0x7C00 (ATmega328P) */
#define BOOT_RECORD_ADDR (BOOT_START - SPM_PAGESIZE) /* the validity record's page */
#define BOOT_APP_LIMIT BOOT_RECORD_ADDR              /* the application: [0, BOOT_APP_LIMIT) */

/* The validity record's words: boot_format.h. */

/* The application's interrupt vector table ends at the ADC's vector (21), the last one it uses: its own
 * table (app_startup.S) has these slots, not the device's 26. */
#define BOOT_APP_VECTORS 22
/* The application image descriptor (boot_format.h): right after that table, at the same place in every
 * image for the device (0x2C on the ATmega88, 0x58 on the ATmega168/328P). At the end of an upload psboot
 * refuses to mark it valid if a descriptor is there and the flash disagrees. */
#define BOOT_DESCRIPTOR_ADDR (BOOT_APP_VECTORS * (_VECTORS_SIZE / 26))

/* The hand-over, in the first SRAM bytes (SRAM survives a reset; the application's .data starts after
 * BOOT_HANDOVER_BYTES, so none of its variables lands here): a marker word, then a cause byte.
 *   marker BOOT_MARKER:    the application's `boot` (or its STK500 sync detector) asks for the
 *                          bootloader and lets the watchdog reset the chip;
 *   marker BOOT_LISTENING: the bootloader was listening with the watchdog as its timeout, or finished an
 *                          upload, and reset the chip on purpose; the cause byte holds the flags to report.
 * The bootloader clears MCUSR (it must, to switch the watchdog off) and hands the reset flags to the
 * application in GPIOR0, with BOOT_UPLOADED set when an upload has just finished and BOOT_REQUESTED when
 * the application asked for the bootloader. */
#define BOOT_HANDOVER_ADDR RAMSTART
#define BOOT_HANDOVER_BYTES 4
#define BOOT_HANDOVER_MARKER 0
#define BOOT_HANDOVER_CAUSE 2
#define BOOT_MARKER 0xB007
#define BOOT_LISTENING 0x5EED
#define BOOT_UPLOADED 0x80
#define BOOT_REQUESTED 0x40

#endif
