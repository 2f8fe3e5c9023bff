# psboot, the bootloader (docs/bootloader.md), for the AVR_MCU of this AVR build: build/fw/psboot-<mcu>.elf/
# .hex (atmega88, atmega168, atmega328p), the product device's also as psboot.elf/.hex (PSC_PLAIN_NAMES).
# It is placed in the 1 KB boot section (BOOTSZ = 512 words, PSC_BOOT_BYTES); the linker's flash region
# refuses an image that does not fit it, and the application's limit is computed for it.
set(PSC_BOOT_BYTES 1024 CACHE STRING "boot section size (BOOTSZ = 512 words)")
# flash and SPM page size per device (the datasheet; boot_layout.hpp checks them against avr-libc's)
set(_flash_atmega88 8192)
set(_flash_atmega168 16384)
set(_flash_atmega328p 32768)
set(_page_atmega88 64)
set(_page_atmega168 128)
set(_page_atmega328p 128)
# The application: [0, PSC_APP_LIMIT), below the validity record's page under the boot section.
math(EXPR PSC_APP_LIMIT "${_flash_${AVR_MCU}} - ${PSC_BOOT_BYTES} - ${_page_${AVR_MCU}}")
set(PSC_APP_LIMIT ${PSC_APP_LIMIT} PARENT_SCOPE)
# The application's .data starts after the bootloader hand-over at the start of SRAM (boot_layout.h).
set(PSC_HANDOVER_BYTES 4 PARENT_SCOPE)
math(EXPR _boot_start "${_flash_${AVR_MCU}} - ${PSC_BOOT_BYTES}" OUTPUT_FORMAT HEXADECIMAL)

add_executable(psboot ${CMAKE_CURRENT_SOURCE_DIR}/psboot.S)
set_target_properties(psboot PROPERTIES LINKER_LANGUAGE C)  # CMAKE_ASM_FLAGS has -x assembler-with-cpp
set_target_properties(psboot PROPERTIES OUTPUT_NAME psboot-${AVR_MCU})
if(PSC_PLAIN_NAMES)
  set_target_properties(psboot PROPERTIES PSC_PLAIN_NAME psboot)
endif()
string(REGEX REPLACE "[^0-9]" "" _f_cpu_hz "${AVR_F_CPU}")  # the assembler takes no UL suffix
target_compile_definitions(psboot PRIVATE PSC_BOOT_BYTES=${PSC_BOOT_BYTES} F_CPU=${_f_cpu_hz})
target_link_options(psboot PRIVATE -nostartfiles -nostdlib -fno-lto -Wl,--section-start=.text=${_boot_start}
  -Wl,--defsym=__TEXT_REGION_LENGTH__=${_flash_${AVR_MCU}})
psc_avr_image(psboot)
