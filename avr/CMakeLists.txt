# The AVR side, configured by the top-level build as an ExternalProject with cmake/avr-gcc.cmake.
cmake_minimum_required(VERSION 3.16)
# A tree configured before round 6 (docs/firmware.md) has the ATmega88's old PSC_PANEL default (OFF) in its
# cache: dropped once, so that the new default (ON, below) applies there too. (Before project(): its cache
# entry says the tree was configured before.)
if(DEFINED CACHE{pscontrol_avr_BINARY_DIR} AND NOT DEFINED CACHE{PSC_PANEL_DEFAULT_ON})
  unset(PSC_PANEL CACHE)
endif()
set(PSC_PANEL_DEFAULT_ON ON CACHE INTERNAL "PSC_PANEL's default is ON for every device")
project(pscontrol_avr CXX C ASM)

get_filename_component(PSC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
if(NOT FW_OUTPUT_DIR)
  set(FW_OUTPUT_DIR ${CMAKE_BINARY_DIR}/fw)
endif()
include(${PSC_ROOT}/cmake/avr-image.cmake)
# -gdwarf-2 (debug sections only, the code is the same): the LTO output's line table attributes the bytes
# per module (cmake/module-sizes.cmake). Set here, not in the toolchain file, whose flags a build tree
# caches at its first configure: an existing tree would never get it.
add_compile_options(-gdwarf-2)
add_link_options(-gdwarf-2)
option(PSC_WERROR "Treat compiler warnings as errors" OFF)
# The product device's build (the ATmega88) also writes its images under the plain names (pscontrol.hex,
# psboot.hex, pscontrol_test.hex)
option(PSC_PLAIN_NAMES "Copy this device's application and bootloader images to the plain names" OFF)
if(PSC_WERROR)
  add_compile_options(-Werror)
endif()

add_subdirectory(${PSC_ROOT}/lib/pscontrol ${CMAKE_BINARY_DIR}/pscontrol)
add_subdirectory(${PSC_ROOT}/lib/psapp ${CMAKE_BINARY_DIR}/psapp)

add_subdirectory(${PSC_ROOT}/bootloader ${CMAKE_BINARY_DIR}/bootloader)

set(PSCONTROL_SOURCES
  app/control.cpp app/ee_writer.cpp app/event_log.cpp app/main.cpp app/sampler.cpp app/shell.cpp
  app/store.cpp app/text.cpp
  drivers/adc.cpp drivers/bootloader.cpp drivers/pwm.cpp drivers/reset_cause.cpp drivers/tick.cpp drivers/uart.cpp)
# The operator panel (issue 14, docs/panel.md): the LCD and the buttons, in every device's image (the
# ATmega88's too since round 6: docs/firmware.md). -DPSC_PANEL=OFF builds the application without it
# (the size probe below always includes it: build/fw/pscontrol-sizeprobe.modules.txt).
option(PSC_PANEL "Build the operator panel (LCD, buttons) into the application" ON)
set(PANEL_SOURCES app/panel.cpp drivers/buttons.cpp drivers/lcd.cpp)
set(PSCONTROL_CORE_SOURCES ${PSCONTROL_SOURCES})  # without the panel (the test twin below)
set(PSCONTROL_PANEL_SOURCES ${PSCONTROL_SOURCES} ${PANEL_SOURCES})
set(PSC_PANEL_DEFINITION "")
if(PSC_PANEL)
  set(PSCONTROL_SOURCES ${PSCONTROL_PANEL_SOURCES})
  set(PSC_PANEL_DEFINITION PSC_PANEL=1)
endif()

# The application knows where the bootloader is (boot_layout.hpp), and the linker refuses an image that
# would reach the validity record's page below the boot section.
function(psc_app_limits target)
  target_compile_definitions(${target} PRIVATE PSC_BOOT_BYTES=${PSC_BOOT_BYTES} PSC_APP_LIMIT=${PSC_APP_LIMIT})
  target_include_directories(${target} PRIVATE ${PSC_ROOT}/bootloader)
  target_link_options(${target} PRIVATE -Wl,--defsym=__TEXT_REGION_LENGTH__=${PSC_APP_LIMIT})
  # .data after the hand-over area at the start of SRAM (boot_layout.h; checked in boot_layout_check.cpp)
  target_compile_definitions(${target} PRIVATE PSC_HANDOVER_BYTES=${PSC_HANDOVER_BYTES})
  math(EXPR _data_start "0x800100 + ${PSC_HANDOVER_BYTES}" OUTPUT_FORMAT HEXADECIMAL)
  target_link_options(${target} PRIVATE -Wl,--section-start=.data=${_data_start})
  # boot_layout.hpp's static_assert ties this number to avr-libc's FLASHEND and SPM_PAGESIZE
  target_sources(${target} PRIVATE ${PSC_ROOT}/bootloader/boot_layout_check.cpp)
  # Its own vector table and start-up code instead of the C runtime's (app_startup.S: 16 B less), then
  # the image descriptor after the table, stamped with the image's length and CRC after linking
  # (psc_avr_image runs psstamp): psboot refuses an upload that disagrees with it (docs/bootloader.md).
  # The two in this order: the table first in flash.
  target_link_options(${target} PRIVATE -nostartfiles)
  target_sources(${target} PRIVATE ${PSC_ROOT}/bootloader/app_startup.S ${PSC_ROOT}/bootloader/app_descriptor.S)
  set_target_properties(${target} PROPERTIES PSC_IMAGE_DESCRIPTOR ON)
endfunction()

if(AVR_MCU STREQUAL "atmega88")
  # Cycle and flash benchmark of the five laws, and cross-check of the AVR build against the host build.
  add_executable(controller_bench bench/controller_bench.cpp)
  target_include_directories(controller_bench PRIVATE ${PSC_ROOT}/tests/bench)
  target_link_libraries(controller_bench PRIVATE pscontrol)
  psc_avr_image(controller_bench)

  # Flash per law: LTO folds the laws into one update(), so they are sized from a plain -Os compile of
  # the controller (build/fw/controller_laws.sizes.txt, read by bench_controllers).
  add_library(controller_laws_probe OBJECT ${PSC_ROOT}/lib/pscontrol/src/controller.cpp)
  target_include_directories(controller_laws_probe PRIVATE ${PSC_ROOT}/lib/pscontrol/include)
  target_compile_options(controller_laws_probe PRIVATE -fno-lto)
  add_custom_target(controller_laws_sizes ALL
    COMMAND ${AVR_NM} -C -S --size-sort -t d $<TARGET_OBJECTS:controller_laws_probe> > ${FW_OUTPUT_DIR}/controller_laws.sizes.txt
    DEPENDS controller_laws_probe COMMAND_EXPAND_LISTS VERBATIM)

  # Links floats on purpose (see the file); checked by the test float_check_rejects_soft_float.
  add_executable(float_canary tests/float_canary.cpp)
  set_target_properties(float_canary PROPERTIES SUFFIX ".canary" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/canary)

  # Test image of the simavr harness (tests/sim).
  add_executable(harness_probe ${PSC_ROOT}/tests/sim/firmware/harness_probe.cpp)
  psc_avr_image(harness_probe)
  # ... and of its LCD and buttons (tests/sim/test_lcd.cpp).
  add_executable(lcd_probe ${PSC_ROOT}/tests/sim/firmware/lcd_probe.cpp)
  psc_avr_image(lcd_probe)

  # The size probe: the application linked with enlarged memory regions, so that its bytes per module
  # (build/fw/pscontrol-sizeprobe.modules.txt) are known also when the product image no longer fits and
  # the linker refuses it. Not an image.
  # (with the panel, whether the image has it or not)
  add_library(pscontrol_app OBJECT ${PSCONTROL_PANEL_SOURCES})
  target_link_libraries(pscontrol_app PRIVATE psapp)
  target_compile_definitions(pscontrol_app PRIVATE PSC_BOOT_BYTES=${PSC_BOOT_BYTES} PSC_PANEL=1)
  target_include_directories(pscontrol_app PRIVATE ${PSC_ROOT}/bootloader)
  add_custom_target(pscontrol_size_probe ALL
    COMMAND ${CMAKE_CXX_COMPILER} -mmcu=${AVR_MCU} -Os -gdwarf-2 -flto -mcall-prologues -Wl,--gc-sections
            -Wl,--defsym=__TEXT_REGION_LENGTH__=32768 -Wl,--defsym=__DATA_REGION_LENGTH__=65280
            -Wl,-Map=${FW_OUTPUT_DIR}/pscontrol-sizeprobe.map
            $<TARGET_OBJECTS:pscontrol_app> $<TARGET_FILE:psapp> $<TARGET_FILE:pscontrol> -o ${FW_OUTPUT_DIR}/pscontrol-sizeprobe.elf
    COMMAND ${CMAKE_COMMAND} -DELF=${FW_OUTPUT_DIR}/pscontrol-sizeprobe.elf -DNM=${AVR_NM} -DROOT=${PSC_ROOT}
            -DLIMIT=${PSC_APP_LIMIT} -DQUIET=ON -P ${PSC_ROOT}/cmake/module-sizes.cmake
    COMMENT "pscontrol size probe (regions enlarged: not an image)"
    DEPENDS pscontrol_app psapp pscontrol COMMAND_EXPAND_LISTS VERBATIM)

  # Checks that the linker enforces the application limit: the application plus 1 KB of flash data
  # must not link (test application_limit_is_enforced). Not part of `all`.
  add_executable(limit_canary EXCLUDE_FROM_ALL ${PSCONTROL_SOURCES} tests/limit_canary.cpp)
  target_compile_definitions(limit_canary PRIVATE ${PSC_PANEL_DEFINITION})
  target_link_libraries(limit_canary PRIVATE psapp)
  target_link_options(limit_canary PRIVATE -Wl,--undefined=psc_limit_canary_padding)
  psc_app_limits(limit_canary)

  # The application plus a handler for a vector its table has no slot for: must fail to link (test
  # unused_vector_handler_is_refused). Not part of `all`.
  add_executable(vector_canary EXCLUDE_FROM_ALL ${PSCONTROL_SOURCES} tests/vector_canary.cpp)
  target_link_libraries(vector_canary PRIVATE psapp)
  psc_app_limits(vector_canary)
endif()

# The application: build/fw/pscontrol-<mcu>.elf/.hex (the linker refuses one above PSC_APP_LIMIT). The
# product's (the ATmega88: PSC_PLAIN_NAMES) also as pscontrol.elf/.hex, with its bytes per module printed
# (build/fw/pscontrol-atmega88.modules.txt, docs/firmware.md), and its twin with test hooks (test-hang:
# stops feeding the watchdog) as pscontrol_test.elf/.hex, without the panel. With it, the twin would fill
# the ATmega88's 7104 B to 22 B (the panel image leaves 54 B, the hook takes 32), and every later byte of
# the product would first break the twin; its tests, the watchdog's and the bootloader's upgrades, do not
# need the panel.
add_executable(pscontrol_fw ${PSCONTROL_SOURCES})
target_compile_definitions(pscontrol_fw PRIVATE ${PSC_PANEL_DEFINITION})
set_target_properties(pscontrol_fw PROPERTIES OUTPUT_NAME pscontrol-${AVR_MCU})
if(PSC_PLAIN_NAMES)
  set_target_properties(pscontrol_fw PROPERTIES PSC_PLAIN_NAME pscontrol)
endif()
target_link_libraries(pscontrol_fw PRIVATE psapp)
psc_app_limits(pscontrol_fw)
psc_avr_image(pscontrol_fw)
if(PSC_PLAIN_NAMES)
  add_custom_command(TARGET pscontrol_fw POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DELF=${FW_OUTPUT_DIR}/pscontrol-${AVR_MCU}.elf -DNM=${AVR_NM} -DROOT=${PSC_ROOT}
            -DLIMIT=${PSC_APP_LIMIT} -P ${PSC_ROOT}/cmake/module-sizes.cmake
    VERBATIM)
  add_executable(pscontrol_fw_test ${PSCONTROL_CORE_SOURCES})
  set_target_properties(pscontrol_fw_test PROPERTIES OUTPUT_NAME pscontrol_test)
  target_compile_definitions(pscontrol_fw_test PRIVATE PSC_TEST_HOOKS=1)
  target_link_libraries(pscontrol_fw_test PRIVATE psapp)
  psc_app_limits(pscontrol_fw_test)
  psc_avr_image(pscontrol_fw_test)
endif()
