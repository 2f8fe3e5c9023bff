/* The device-independent numbers of psboot's formats in flash: the validity record's words and the
 * application image descriptor. Plain numbers with no device header, so that the host stamping tool
 * (bootloader/psstamp.cpp) and the host tests read the same ones as psboot (assembler) and the
 * application; the addresses depend on the device and live in boot_layout.h, which includes this.
 *
 * The validity record (at BOOT_RECORD_ADDR): three words, magic, length, crc (the rest of the page 0xFF).
 *   magic 0xFFFF (erased): no upload ever ran -> the application is valid if its first word is
 *                          programmed (ISP, or preloaded together with the bootloader)
 *   IN_PROGRESS:           an upload started and did not finish, or did not match the image's
 *                          descriptor -> never start the application
 *   VALID:                 an upload finished: `length` bytes from 0 with CRC-16/CCITT-FALSE `crc` */
#define BOOT_RECORD_VALID 0xC0DE
#define BOOT_RECORD_IN_PROGRESS 0x0B5E
#define BOOT_RECORD_MAGIC 0
#define BOOT_RECORD_LENGTH 2
#define BOOT_RECORD_CRC 4

/* The application image descriptor (at BOOT_DESCRIPTOR_ADDR): what the build says the image is, so that
 * psboot can tell a whole upload from a truncated, padded or holed one (docs/bootloader.md, "The image
 * descriptor"). Eight bytes, little-endian, right after the interrupt vector table
 * (bootloader/app_descriptor.S): near the START of the image, so that an upload cut short still has it.
 *   +0  magic   BOOT_DESCRIPTOR_MAGIC (32 bits: a student's program has arbitrary bytes here, and a false
 *               match would refuse it)
 *   +4  length  bytes of the image from address 0 (.text + .data), filled in by psstamp after linking
 *   +6  crc     CRC-16/CCITT-FALSE (psboot's: polynomial 0x1021 from 0xFFFF) of [0, length) with these
 *               two crc bytes EXCLUDED (skipped, not zeroed), filled in by psstamp */
#ifndef PSC_BOOT_FORMAT_H
#define PSC_BOOT_FORMAT_H

#define BOOT_DESCRIPTOR_MAGIC 0x1DE5C0A7 /* bytes A7 C0 E5 1D in flash (no UL: the assembler reads it too) */
#define BOOT_DESCRIPTOR_LENGTH 4
#define BOOT_DESCRIPTOR_CRC 6
#define BOOT_DESCRIPTOR_BYTES 8

#endif
