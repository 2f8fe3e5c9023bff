/* The application's interrupt vector table and reset code, in place of avr-libc's C runtime (the
 * application links with -nostartfiles: psc_app_limits(), avr/CMakeLists.txt).
 *
 * Why not the C runtime's: its table has a slot for every vector of the device (26), where the
 * application uses none above the ADC's (BOOT_APP_VECTORS, boot_layout.h), and it calls main and then
 * exit, where main never returns. This table stops after the ADC's vector and main runs straight on from
 * the start-up code in .init9: 16 B less on the ATmega88. The vectors beyond the table are defined here,
 * so that a handler for one of them fails the link ("multiple definition of __vector_22") instead of
 * never running.
 *
 * The image descriptor (app_descriptor.S, also section .vectors, linked after this file) follows the
 * table, at BOOT_DESCRIPTOR_ADDR, where psboot reads it.
 *
 * Start-up order, as in the C runtime: .init0 here (r1 = 0, the stack at RAMEND: psboot starts the
 * application only straight after a reset, but the stack is set anyway, so that a restart from a
 * missing handler does not lose stack), .init3 read_reset_cause (reset_cause.cpp), .init4 libgcc's __do_clear_bss, .init9 main
 * (main.cpp). */
#include <avr/io.h>

#include "boot_layout.h"

#if _VECTORS_SIZE / 26 == 4
#define VECTOR jmp  /* 4-byte slots: ATmega168/328P */
#else
#define VECTOR rjmp /* 2-byte slots: ATmega88 */
#endif
#if ADC_vect_num + 1 != BOOT_APP_VECTORS
#error "BOOT_APP_VECTORS must end the table at the ADC's vector, the last one the application uses"
#endif

    /* an interrupt without a handler restarts the application, as with the C runtime (whose slots jump
     * to a __bad_interrupt that jumps here: one jump less) */
    .macro vector n
    .weak __vector_\n
    .set __vector_\n, __vectors
    VECTOR __vector_\n
    .endm

    .section .vectors, "ax", @progbits
    .global __vectors
    .type __vectors, @function
__vectors:
    VECTOR __init
    vector 1
    vector 2
    vector 3
    vector 4
    vector 5
    vector 6
    vector 7
    vector 8
    vector 9
    vector 10
    vector 11
    vector 12
    vector 13
    vector 14
    vector 15
    vector 16
    vector 17
    vector 18
    vector 19
    vector 20
    vector 21
    .if . - __vectors - BOOT_APP_VECTORS * (_VECTORS_SIZE / 26)
    .error "the table does not have BOOT_APP_VECTORS slots"
    .endif
    .size __vectors, . - __vectors

    /* no slot: taken here (see above) */
    .global __vector_22, __vector_23, __vector_24, __vector_25
    .set __vector_22, __vectors
    .set __vector_23, __vectors
    .set __vector_24, __vectors
    .set __vector_25, __vectors

    .section .init0, "ax", @progbits
    .global __init
__init:
    clr r1  /* SREG is not cleared as the C runtime does: a reset clears it, and so does the interrupt
             * whose missing handler jumps here (I, the only flag that matters) */
    ldi r28, lo8(RAMEND)
    ldi r29, hi8(RAMEND)
    out _SFR_IO_ADDR(SPH), r29
    out _SFR_IO_ADDR(SPL), r28

/* The device note the C runtime carries (avr-libc's format: sizes, then a string table with the device's
 * name): avr-objdump/avr-size read it, and pssim takes the MCU of an image from it. Not loaded. */
#define PSC_STR_(x) #x
#define PSC_STR(x) PSC_STR_(x)
    .section .note.gnu.avr.deviceinfo, "", @note
    .long 4                       /* the name's size: "AVR" and its NUL */
    .long .Ldesc_end - .Ldesc
    .long 1                       /* type 1, the only one */
    .asciz "AVR"
.Ldesc:
    .long 0                       /* flash start, size */
    .long FLASHEND + 1
    .long RAMSTART                /* SRAM start, size */
    .long RAMEND - RAMSTART + 1
    .long 0                       /* EEPROM start, size */
    .long E2END + 1
.Loffsets:
    .long .Loffsets_end - .Loffsets /* the offset table's size */
    .long .Lname - .Lstrings        /* the device name's offset in the string table */
.Loffsets_end:
.Lstrings:
    .byte 0
.Lname:
    .asciz PSC_STR(__AVR_DEVICE_NAME__)
    .byte 0
.Ldesc_end:
    .balign 4
