/* psboot: the pscontrol bootloader (docs/bootloader.md). An STK500v1 subset for stock `avrdude -c arduino`
 * in the 1 KB boot section, with an application validity record that Optiboot and urboot do not keep:
 * an interrupted upload never starts, a corrupted application is detected, any plain .hex works, and
 * an upload that disagrees with the image descriptor of a pscontrol image (truncated, holed, padded) is
 * never marked valid.
 *
 * Assembler, because the C++ version with the same behaviour was 1.1 KB (avr-g++ 5.4 -Os, every option
 * tried): it did not fit the 512-word boot section. The structure is the C++ one: a table gives each
 * command's argument count, every command is read whole and executed only after its CRC_EOP.
 *
 * No C runtime, no interrupts (simavr 1.6 ignores IVSEL; polling is right on hardware as well), no
 * .data/.bss: state in registers, buffers at fixed SRAM addresses after the hand-over area. The listening
 * times out through the watchdog, and the application is always started by a reset, so it finds every
 * peripheral in its reset state and the watchdog off.
 *
 * Registers (the bootloader owns all of them; r1 is zero as in C):
 *   r18 command    r19 state (bit 0 programming mode, bit 1 upload running)
 *   r22:r23 length of a read/program command (r23 high)     r17 its memory type ('F' or 'E')
 *   Y (r29:r28) the byte address from the last load-address   r13:r12 end of the flash written so far
 *   r15:r14 CRC   r11:r10 CRC from the record or the image descriptor   r21:r20 record magic for write_record
 *   r2 reset flags from MCUSR   r3 the cause to report   r4 listen?   r5 watchdog setting for listening
 *   r16, r17 (after a command's arguments are used), r24, r25, r0, X, Z: scratch */
#include <avr/io.h>

#include "boot_layout.h"

/* STK500v1 (Atmel AVR061), the subset avrdude 7.1 sends with -c arduino */
#define STK_OK 0x10
#define STK_FAILED 0x11
#define STK_UNKNOWN 0x12
#define STK_INSYNC 0x14
#define STK_NOSYNC 0x15
#define CRC_EOP 0x20
#define CMD_GET_SYNC 0x30
#define CMD_GET_PARAMETER 0x41
#define CMD_SET_DEVICE 0x42
#define CMD_SET_DEVICE_EXT 0x45
#define CMD_ENTER_PROGMODE 0x50
#define CMD_LEAVE_PROGMODE 0x51
#define CMD_CHIP_ERASE 0x52
#define CMD_LOAD_ADDRESS 0x55
#define CMD_UNIVERSAL 0x56
#define CMD_PROG_PAGE 0x64
#define CMD_READ_PAGE 0x74
#define CMD_READ_SIGN 0x75

#define PROGMODE 0 /* r19 bits */
#define UPLOADING 1

/* SRAM after the hand-over: a command's arguments, then (from DATA) a page being programmed; then the
 * record's page image. */
#define ARGS (BOOT_HANDOVER_ADDR + BOOT_HANDOVER_BYTES)
#define DATA (ARGS + 3)
#define RECORD_PAGE (DATA + SPM_PAGESIZE)

/* watchdog settings (WDE: a reset, no interrupt) */
#define WDT_LISTEN_RESET (_BV(WDE) | _BV(WDP2) | _BV(WDP1))     /* 1 s after power-on or the button */
#define WDT_LISTEN_REQUESTED (_BV(WDE) | _BV(WDP3) | _BV(WDP0)) /* 8 s after the application's `boot` */
#define WDT_START_SOON (_BV(WDE) | _BV(WDP0))                   /* 32 ms: the last reply leaves first */

#define IO(r) _SFR_IO_ADDR(r)
#define MEM(r) _SFR_MEM_ADDR(r)

    .section .vectors, "ax", @progbits
    .global __vectors /* the name makes simavr load the ELF here, at the boot section, not at 0 */
__vectors:
    clr r1
    ldi r16, lo8(RAMEND)
    out IO(SPL), r16
    ldi r16, hi8(RAMEND)
    out IO(SPH), r16
    in r2, IO(MCUSR)
    out IO(MCUSR), r1          /* WDRF must be clear before the watchdog can be switched off */
    clr r24
    rcall watchdog             /* off */

    /* The reset cause and whether to listen: power-on and the reset button listen 1 s, the
     * application's marker 8 s, our own watchdog (the end of a listening) and any other reset start a
     * valid application at once. */
    mov r3, r2
    mov r4, r2
    ldi r16, _BV(PORF) | _BV(EXTRF)
    and r4, r16
    ldi r16, WDT_LISTEN_RESET
    mov r5, r16
    lds r24, BOOT_HANDOVER_ADDR + BOOT_HANDOVER_MARKER
    lds r25, BOOT_HANDOVER_ADDR + BOOT_HANDOVER_MARKER + 1
    sts BOOT_HANDOVER_ADDR + BOOT_HANDOVER_MARKER, r1
    sts BOOT_HANDOVER_ADDR + BOOT_HANDOVER_MARKER + 1, r1
    cpi r24, lo8(BOOT_MARKER)
    ldi r16, hi8(BOOT_MARKER)
    cpc r25, r16
    brne 1f
    ldi r16, BOOT_REQUESTED    /* the application asked */
    or r3, r16
    mov r4, r16
    ldi r16, WDT_LISTEN_REQUESTED
    mov r5, r16
    rjmp 2f
1:  cpi r24, lo8(BOOT_LISTENING)
    ldi r16, hi8(BOOT_LISTENING)
    cpc r25, r16
    brne 2f
    ldi r16, _BV(WDRF)
    cp r2, r16
    brne 2f
    lds r3, BOOT_HANDOVER_ADDR + BOOT_HANDOVER_CAUSE /* our own reset: report what started the listening */
    clr r4
2:  out IO(GPIOR0), r3
    rcall app_valid
    breq serial_init           /* no valid application: stay, without a timeout */
    tst r4
    brne 3f
    clr r30                    /* start the application (only ever straight after a reset) */
    clr r31
    ijmp
3:  mov r24, r5
    rcall arm                  /* listen with the watchdog as the timeout */

serial_init:
    /* U2X before UBRR: simavr 1.6 takes the rate when UBRR0L is written. 8N1 is UCSR0C's reset value. */
    ldi r16, _BV(U2X0)
    sts MEM(UCSR0A), r16
    ldi r16, F_CPU / (8 * 38400) - 1 /* 25: 38 462 baud at 8 MHz, +0.2 % */
    sts MEM(UBRR0L), r16
    ldi r16, _BV(RXEN0) | _BV(TXEN0)
    sts MEM(UCSR0B), r16
    clr r19
    clr r12
    clr r13

command:
    rcall get
    cpi r24, CRC_EOP           /* never a command: a stray end of one whose start was lost. Skipped, */
    breq command               /* so that a stream of syncs falls back in step */
    mov r18, r24
    ldi r30, lo8(arguments)    /* the number of argument bytes: r25 */
    ldi r31, hi8(arguments)
4:  lpm r16, Z+
    lpm r25, Z+
    cp r16, r18
    breq 5f
    tst r16
    brne 4b                    /* the table ends in 0, 0: no arguments */
5:  ldi r26, lo8(ARGS)
    ldi r27, hi8(ARGS)
    rcall get_into
    lds r23, ARGS              /* length (big-endian) and memory type of read/program page */
    lds r22, ARGS + 1
    lds r17, ARGS + 2
    cpi r18, CMD_PROG_PAGE
    brne 6f
    ldi r16, SPM_PAGESIZE      /* more than a page: not a command of ours, resynchronise, write nothing */
    cp r16, r22
    cpc r1, r23
    brlo 7f
    ldi r26, lo8(DATA)
    ldi r27, hi8(DATA)
    rcall erase_buffer         /* a short last page is padded with erased bytes */
    ldi r26, lo8(DATA)
    ldi r27, hi8(DATA)
    mov r25, r22
    rcall get_into
6:  rcall get                  /* every command ends in CRC_EOP, or it is not executed */
    cpi r24, CRC_EOP
    breq 8f
7:  rjmp nosync
8:    ldi r24, STK_INSYNC
    rcall put

    cpi r18, CMD_GET_PARAMETER
    brne 1f
    lds r16, ARGS              /* software major version 8 (avrdude prints it), 3 for the rest */
    ldi r24, 3
    cpi r16, 0x81
    brne 2f
    ldi r24, 8
2:  rjmp value_ok

1:  cpi r18, CMD_ENTER_PROGMODE
    brne 1f
    ori r19, _BV(PROGMODE)
    rjmp ok

1:  cpi r18, CMD_LOAD_ADDRESS  /* a word address, for EEPROM as well (avrdude's a_div 2) */
    brne 1f
    lds r28, ARGS
    lds r29, ARGS + 1
    lsl r28
    rol r29
    rjmp ok

1:  cpi r18, CMD_UNIVERSAL
    brne 1f
    /* 0x30 0 i: signature byte i; 0x50/0x58 with 0 or 8: low, lock, extended, high fuse (Z = 0..3
     * through BLBSET); chip erase (0xAC 0x80) and the rest: 0, nothing done (pages are erased as they
     * are written) */
    lds r16, ARGS
    lds r25, ARGS + 1
    clr r24
    cpi r16, 0x30
    brne 2f
    ldi r30, lo8(signature)
    ldi r31, hi8(signature)
    andi r17, 3
    add r30, r17
    adc r31, r1
    lpm r24, Z
    rjmp value_ok
2:  mov r24, r16
    andi r24, 0xF7
    cpi r24, 0x50
    ldi r24, 0
    brne value_ok
    clr r31                    /* Z = bit 3 of the first byte | bit 3 of the second, shifted to bit 1 */
    bst r16, 3
    bld r31, 0
    lsr r25
    lsr r25
    andi r25, 2
    or r31, r25
    mov r30, r31
    clr r31
    ldi r24, _BV(BLBSET) | _BV(SPMEN)
    out IO(SPMCSR), r24
    lpm r24, Z
    rjmp value_ok

1:  cpi r18, CMD_READ_SIGN
    brne 1f
    ldi r30, lo8(signature)
    ldi r31, hi8(signature)
    ldi r25, 3
2:  lpm r24, Z+
    rcall put
    dec r25
    brne 2b
    rjmp ok

1:  cpi r18, CMD_READ_PAGE     /* avrdude reads at most a page: the low length byte counts */
    brne 1f
    tst r22
    breq ok
2:  movw r30, r28
    lpm r24, Z
    cpi r17, 'F'
    breq 3f
    rcall eeprom_wait
    in r24, IO(EEDR)
3:  rcall put
    adiw r28, 1
    dec r22
    brne 2b
    rjmp ok

/* the replies, here in the middle of the handlers so that their branches reach */
value_ok:                     /* a value, then OK */
    rcall put
    rjmp ok
nosync:
    ldi r24, STK_NOSYNC
    rjmp reply_value
failed:
    ldi r24, STK_FAILED
    rjmp reply_value
ok:
    ldi r24, STK_OK
reply_value:
    rcall put
    rjmp command

1:  cpi r18, CMD_PROG_PAGE
    brne 1f
    sbrs r19, PROGMODE
    rjmp failed
    cpi r17, 'E'
    breq program_eeprom
    cpi r17, 'F'
    brne failed
    /* flash: the application area only, from a page start; never the record or the boot section */
    mov r16, r28
    andi r16, SPM_PAGESIZE - 1
    brne failed
    cpi r28, lo8(BOOT_APP_LIMIT)
    ldi r16, hi8(BOOT_APP_LIMIT)
    cpc r29, r16
    brsh failed
    sbrc r19, UPLOADING
    rjmp 2f
    ori r19, _BV(UPLOADING)    /* the first page of an upload: the old application is no longer whole */
    ldi r30, lo8(BOOT_RECORD_ADDR) /* ... unless an earlier upload already said so: the record page is */
    ldi r31, hi8(BOOT_RECORD_ADDR) /* only ever rewritten while the application area is whole, since a */
    lpm r20, Z+                    /* power cut inside that rewrite leaves it erased (first-word rule) */
    lpm r21, Z
    cpi r20, lo8(BOOT_RECORD_IN_PROGRESS)
    brne 3f
    cpi r21, hi8(BOOT_RECORD_IN_PROGRESS)
    breq 2f
3:  ldi r20, lo8(BOOT_RECORD_IN_PROGRESS)
    ldi r21, hi8(BOOT_RECORD_IN_PROGRESS)
    rcall write_record
2:  movw r30, r28
    ldi r26, lo8(DATA)
    ldi r27, hi8(DATA)
    rcall program_page
    movw r24, r28              /* the end of the flash written: max(top, address + length) */
    add r24, r22
    adc r25, r23
    cp r12, r24
    cpc r13, r25
    brsh ok
    movw r12, r24
    rjmp ok

program_eeprom:               /* address + length <= E2END + 1 */
    movw r24, r28
    add r24, r22
    adc r25, r23
    cpi r24, lo8(E2END + 2)
    ldi r16, hi8(E2END + 2)
    cpc r25, r16
    brsh failed
    tst r22
    breq ok
    ldi r26, lo8(DATA)
    ldi r27, hi8(DATA)
    movw r30, r28
2:  movw r24, r28
    rcall eeprom_address
    ld r16, X+
    out IO(EEDR), r16
    sbi IO(EECR), EEMPE        /* EEPE within four cycles of EEMPE */
    sbi IO(EECR), EEPE
    adiw r28, 1
    dec r22
    brne 2b
    movw r28, r30
    rjmp ok

1:  cpi r18, CMD_LEAVE_PROGMODE
    brne 1f
    sbrs r19, UPLOADING
    rjmp 2f
    rcall image_matches        /* a pscontrol image that disagrees with its descriptor: the record */
    breq 4f                    /* stays "in progress", we stay, and avrdude hears FAILED */
    clr r19
    clr r12
    clr r13
    rjmp failed
4:  rcall crc_of_flash         /* the upload is whole: record its length and CRC */
    ldi r20, lo8(BOOT_RECORD_VALID)
    ldi r21, hi8(BOOT_RECORD_VALID)
    rcall write_record
    sbi IO(GPIOR0), 7          /* BOOT_UPLOADED */
2:  clr r19
    rcall app_valid
    brne 3f
    clr r12                    /* nothing to start: stay; the next upload's end starts from 0 */
    clr r13
    rjmp ok
3:  ldi r24, STK_OK            /* the reply first, then a reset into the application */
    rcall put
    in r3, IO(GPIOR0)
    ldi r24, WDT_START_SOON
    rcall arm
    rjmp .-2

1:  ldi r24, STK_OK            /* commands that need nothing done, and the unknown ones */
    cpi r18, CMD_GET_SYNC
    breq 2f
    cpi r18, CMD_CHIP_ERASE
    breq 2f
    cpi r18, CMD_SET_DEVICE
    breq 2f
    cpi r18, CMD_SET_DEVICE_EXT
    breq 2f
    ldi r24, STK_UNKNOWN
2:  rjmp reply_value

/* ---- subroutines ---- */

/* Every byte received restarts the watchdog: while a client talks, the listening never times out. */
get:
    lds r24, MEM(UCSR0A)
    sbrs r24, RXC0
    rjmp get
    wdr
    lds r24, MEM(UDR0)
    ret

/* r25 bytes to X */
get_into:
    tst r25
    breq 2f
1:  rcall get
    st X+, r24
    dec r25
    brne 1b
2:  ret

put:
    lds r0, MEM(UCSR0A)
    sbrs r0, UDRE0
    rjmp put
    sts MEM(UDR0), r24
    ret

/* the hand-over for our own watchdog reset (cause r3), then the watchdog with setting r24 */
arm:
    sts BOOT_HANDOVER_ADDR + BOOT_HANDOVER_CAUSE, r3
    ldi r16, lo8(BOOT_LISTENING)
    sts BOOT_HANDOVER_ADDR + BOOT_HANDOVER_MARKER, r16
    ldi r16, hi8(BOOT_LISTENING)
    sts BOOT_HANDOVER_ADDR + BOOT_HANDOVER_MARKER + 1, r16
watchdog:                     /* WDTCSR = r24, in the timed sequence; off first: simavr 1.6 keeps a */
    ldi r16, _BV(WDCE) | _BV(WDE) /* running timeout when only the prescaler changes (docs/simulation.md) */
    sts MEM(WDTCSR), r16
    sts MEM(WDTCSR), r1
    sts MEM(WDTCSR), r16
    sts MEM(WDTCSR), r24
    ret

/* EEAR = r25:r24 once no EEPROM write runs (SPM and EEPROM reads must wait for it too) */
eeprom_address:
    rcall eeprom_wait_only
    out IO(EEARH), r25
    out IO(EEARL), r24
    ret
/* EEPROM byte at Y into EEDR */
eeprom_wait:
    movw r24, r28
    rcall eeprom_address
    sbi IO(EECR), EERE
    ret
eeprom_wait_only:
    sbic IO(EECR), EEPE
    rjmp eeprom_wait_only
    ret

/* A page of erased bytes at X */
erase_buffer:
    ldi r25, SPM_PAGESIZE
    ldi r16, 0xFF
1:  st X+, r16
    dec r25
    brne 1b
    ret

/* One SPM operation r24 at Z (r1:r0 the word for a page fill), then wait until it is done. */
spm_op:
    out IO(SPMCSR), r24
    spm
1:  in r0, IO(SPMCSR)
    sbrc r0, SPMEN
    rjmp 1b
    ret

/* Erase and write the page at Z (page-aligned) from a page of bytes at X. */
program_page:
    rcall eeprom_wait_only     /* SPM is refused while an EEPROM write runs */
    ldi r24, _BV(PGERS) | _BV(SPMEN)
    rcall spm_op
    ldi r25, SPM_PAGESIZE / 2
1:  ld r0, X+
    ld r1, X+
    ldi r24, _BV(SPMEN)
    rcall spm_op
    adiw r30, 2
    dec r25
    brne 1b
    clr r1
    subi r30, lo8(SPM_PAGESIZE)
    sbci r31, hi8(SPM_PAGESIZE)
    ldi r24, _BV(PGWRT) | _BV(SPMEN)
    rcall spm_op
    ldi r24, _BV(RWWSRE) | _BV(SPMEN) /* the application section readable again */
    rjmp spm_op

/* The record page: magic r21:r20, length r13:r12, CRC r15:r14 */
write_record:
    ldi r26, lo8(RECORD_PAGE)
    ldi r27, hi8(RECORD_PAGE)
    rcall erase_buffer
    ldi r26, lo8(RECORD_PAGE)
    ldi r27, hi8(RECORD_PAGE)
    st X+, r20
    st X+, r21
    st X+, r12
    st X+, r13
    st X+, r14
    st X+, r15
    ldi r26, lo8(RECORD_PAGE)
    ldi r27, hi8(RECORD_PAGE)
    ldi r30, lo8(BOOT_RECORD_ADDR)
    ldi r31, hi8(BOOT_RECORD_ADDR)
    rjmp program_page

/* r15:r14 = CRC-16/CCITT-FALSE (polynomial 0x1021 from 0xFFFF) of the flash [0, r13:r12), bit by bit:
 * about 0.1 s for the whole application area at 8 MHz. crc_from_0: of [0, r25:r24); crc_to: continue
 * r15:r14 over [Z, r25:r24) (nothing if Z is already there or past it). Clobbers r16, r17, Z. */
crc_of_flash:
    movw r24, r12
crc_from_0:
    clr r30
    clr r31
    ldi r16, 0xFF
    mov r14, r16
    mov r15, r16
crc_to:
1:  cp r30, r24
    cpc r31, r25
    brsh 4f
    lpm r16, Z+
    eor r15, r16
    ldi r17, 8
2:  lsl r14
    rol r15
    brcc 3f
    ldi r16, 0x21
    eor r14, r16
    ldi r16, 0x10
    eor r15, r16
3:  dec r17
    brne 2b
    rjmp 1b
4:  ret

/* At the end of an upload (r13:r12 the end of the flash written): Z flag set if it may be marked valid.
 * Without the descriptor magic at BOOT_DESCRIPTOR_ADDR (a student's own program, or none written) it
 * may, as before. With it, only if the flash is the image the build described (boot_format.h):
 *   the end written >= its length    (a truncated .hex ends earlier),
 *   all bytes written after it 0xFF  (avrdude fills the last page with 0xFF; a padded .hex does not),
 *   and the CRC of [0, length) without the CRC field matches (a page avrdude skipped, a hole in the
 *   .hex, keeps whatever the flash held there).
 * Clobbers r10, r11, r14..r17, r24..r27, Z. */
image_matches:
    ldi r30, lo8(BOOT_DESCRIPTOR_ADDR)
    ldi r31, hi8(BOOT_DESCRIPTOR_ADDR)
    lpm r24, Z+
    cpi r24, BOOT_DESCRIPTOR_MAGIC & 0xFF
    brne 9f
    lpm r24, Z+
    cpi r24, (BOOT_DESCRIPTOR_MAGIC >> 8) & 0xFF
    brne 9f
    lpm r24, Z+
    cpi r24, (BOOT_DESCRIPTOR_MAGIC >> 16) & 0xFF
    brne 9f
    lpm r24, Z+
    cpi r24, (BOOT_DESCRIPTOR_MAGIC >> 24) & 0xFF
    brne 9f
    lpm r26, Z+                /* X = length */
    lpm r27, Z+
    lpm r10, Z+                /* r11:r10 = its CRC */
    lpm r11, Z
    cp r12, r26
    cpc r13, r27
    brlo 8f                    /* truncated */
    movw r30, r26
1:  cp r30, r12
    cpc r31, r13
    brsh 2f
    lpm r16, Z+
    cpi r16, 0xFF
    breq 1b
8:  ret                        /* padded, or truncated: refused (Z is clear after either branch) */
2:  ldi r24, lo8(BOOT_DESCRIPTOR_ADDR + BOOT_DESCRIPTOR_CRC)
    ldi r25, hi8(BOOT_DESCRIPTOR_ADDR + BOOT_DESCRIPTOR_CRC)
    rcall crc_from_0
    adiw r30, 2                /* the CRC field is not part of its CRC */
    movw r24, r26
    rcall crc_to
    cp r14, r10
    cpc r15, r11
    ret
9:  sez                        /* no descriptor: today's rule */
    ret

/* Z flag clear (r24 != 0) if the application may start: an erased record and a programmed first word
 * (ISP), or a VALID record whose length and CRC match the flash. Clobbers r10..r15, r16, r24, r25, Z. */
app_valid:
    ldi r30, lo8(BOOT_RECORD_ADDR)
    ldi r31, hi8(BOOT_RECORD_ADDR)
    lpm r24, Z+
    lpm r25, Z+
    lpm r12, Z+
    lpm r13, Z+
    lpm r10, Z+
    lpm r11, Z
    cpi r24, 0xFF
    brne 1f
    cpi r25, 0xFF
    brne 1f
    clr r30                    /* never uploaded through us: the application's first word */
    clr r31
    lpm r24, Z+
    lpm r25, Z
    and r24, r25
    com r24                    /* zero (Z set) only for 0xFFFF */
    ret
1:  cpi r24, lo8(BOOT_RECORD_VALID) /* anything else, IN_PROGRESS included: an upload that did not end */
    brne 2f
    cpi r25, hi8(BOOT_RECORD_VALID)
    brne 2f
    ldi r24, lo8(BOOT_APP_LIMIT)
    ldi r25, hi8(BOOT_APP_LIMIT)
    cp r24, r12
    cpc r25, r13
    brlo 2f
    rcall crc_of_flash
    cp r14, r10
    cpc r15, r11
    brne 2f
    clr r24
    inc r24                    /* Z clear */
    ret
2:  clr r24                    /* Z set */
    ret

/* argument bytes before CRC_EOP per command (program page: its data follows the three) */
arguments:
    .byte CMD_GET_PARAMETER, 1, CMD_SET_DEVICE, 20, CMD_SET_DEVICE_EXT, 5, CMD_LOAD_ADDRESS, 2
    .byte CMD_UNIVERSAL, 4, CMD_PROG_PAGE, 3, CMD_READ_PAGE, 3, 0, 0
signature:
    .byte SIGNATURE_0, SIGNATURE_1, SIGNATURE_2, 0
