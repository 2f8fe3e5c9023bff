/* The image descriptor of a pscontrol application (boot_format.h, docs/bootloader.md). Linked into
 * every application image by psc_app_limits() (avr/CMakeLists.txt); psstamp fills in length and CRC
 * after linking.
 *
 * Section .vectors: the default avr linker script places the input sections named .vectors first in
 * .text, the C runtime's vector table (crt*.o, always first on the link line) and then this, so the
 * descriptor lands right after the table, at _VECTORS_SIZE, with no linker script of our own. KEEP()
 * in that script protects it from --gc-sections. Nothing executes it: the vectors jump past it.
 * psstamp checks that it landed at BOOT_DESCRIPTOR_ADDR (the absolute symbol below, from the same
 * header psboot reads), so a different link order fails the build instead of silently dropping the
 * check. Assembler, not C++: no LTO partition can rename or move it. */
#include <avr/io.h>

#include "boot_layout.h"

    .section .vectors, "ax", @progbits
    .global psc_image_descriptor
    .type psc_image_descriptor, @object
psc_image_descriptor:
    .long BOOT_DESCRIPTOR_MAGIC
    .word 0                    /* length: stamped */
    .word 0                    /* crc: stamped */
    .size psc_image_descriptor, . - psc_image_descriptor
#if BOOT_DESCRIPTOR_LENGTH != 4 || BOOT_DESCRIPTOR_CRC != 6
#error "boot_format.h's offsets disagree with the words above"
#endif
    .if . - psc_image_descriptor - BOOT_DESCRIPTOR_BYTES
    .error "the descriptor is not BOOT_DESCRIPTOR_BYTES long"
    .endif

    .global psc_image_descriptor_address
    .set psc_image_descriptor_address, BOOT_DESCRIPTOR_ADDR
