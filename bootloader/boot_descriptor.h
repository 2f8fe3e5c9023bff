/* The application image descriptor: what the build says the image is, so that psboot can tell a whole
 * upload from a truncated or holed one (docs/bootloader.md, "The image descriptor"). Plain numbers with
 * no device header, so that the host stamping tool (bootloader/psstamp.cpp) and the host tests read the
 * same ones as psboot (assembler) and the application; its address is device-dependent and lives in
 * boot_layout.h (BOOT_DESCRIPTOR_ADDR).
 *
 * Eight bytes, little-endian, right after the interrupt vector table (bootloader/app_descriptor.S), near
 * the START of the image so that an upload cut short still contains it:
 *   +0  magic   BOOT_DESCRIPTOR_MAGIC (32 bits: a student's program has arbitrary bytes here, and a false
 *               match would refuse it)
 *   +4  length  bytes of the image from address 0 (.text + .data), filled in by psstamp after linking
 *   +6  crc     CRC-16/CCITT-FALSE (psboot's: polynomial 0x1021 from 0xFFFF) of [0, length) with these
 *               two crc bytes EXCLUDED (skipped, not zeroed), filled in by psstamp */
#ifndef PSC_BOOT_DESCRIPTOR_H
#define PSC_BOOT_DESCRIPTOR_H

#define BOOT_DESCRIPTOR_MAGIC 0x1DE5C0A7 /* bytes A7 C0 E5 1D in flash (no UL: the assembler reads it too) */
#define BOOT_DESCRIPTOR_LENGTH 4
#define BOOT_DESCRIPTOR_CRC 6
#define BOOT_DESCRIPTOR_BYTES 8

#endif
