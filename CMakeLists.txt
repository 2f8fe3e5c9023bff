# pscontrol: one configure builds the host side (g++, C++17) and, as an ExternalProject with its own
# toolchain, the AVR side (avr-g++, C++14). Host executables land in build/bin, AVR images in build/fw.
cmake_minimum_required(VERSION 3.16)
project(pscontrol VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# Warnings are errors in CI and in the developers' presets (CMakePresets.json); a user's plain
# `cmake` build only warns, so a newer compiler's new warning never stops it. The AVR side follows.
option(PSC_WERROR "Treat compiler warnings as errors (host and AVR)" OFF)
add_compile_options(-Wall -Wextra)
if(PSC_WERROR)
  add_compile_options(-Werror)
endif()
# ASan + UBSan on the host code, the harness and the tests (cmake --preset asan, ./run test-asan).
# libsimavr itself is Debian's uninstrumented build; its own never-freed allocations are suppressed
# in tests/sanitizer/lsan.supp.
option(PSC_SANITIZE "Build the host side with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(PSC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(PSC_ROOT ${CMAKE_SOURCE_DIR})
set(FW_OUTPUT_DIR ${CMAKE_BINARY_DIR}/fw)

include(ExternalProject)
# psstamp fills in the image descriptor of the application images after they are linked
# (bootloader/psstamp.cpp, docs/bootloader.md): a host tool, built first and handed to the AVR builds.
add_executable(psstamp bootloader/psstamp.cpp)
target_include_directories(psstamp PRIVATE bootloader)
# ATmega88 images: the controller benchmark, the harness probe, the float canary, the size probe of the
# application against the ATmega88 budget, the bootloader for ATmega88 boards (psboot-atmega88) and,
# once it fits, the ATmega88 product image pscontrol-atmega88 (docs/firmware.md, "Devices and images").
# PSC_REQUIRE_ATMEGA88_IMAGE is the switch: OFF, the image is linked (with its 7104 B limit enforced by
# the linker) only when it fits, and the build prints "ATmega88 image: N B of 7104 B" either way; ON, an
# image that does not fit fails the build.
option(PSC_REQUIRE_ATMEGA88_IMAGE "Fail the build if the ATmega88 product image does not fit its 7104 B" OFF)
ExternalProject_Add(avr_images
  SOURCE_DIR ${CMAKE_SOURCE_DIR}/avr
  BINARY_DIR ${CMAKE_BINARY_DIR}/avr-build
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/cmake/avr-gcc.cmake
             -DFW_OUTPUT_DIR=${FW_OUTPUT_DIR}
             -DCMAKE_BUILD_TYPE=MinSizeRel
             -DPSC_WERROR=${PSC_WERROR}
             -DPSC_STAMP=$<TARGET_FILE:psstamp>
  DEPENDS psstamp
  BUILD_ALWAYS ON
  INSTALL_COMMAND "")
# After the ATmega88 build: the product image if it fits (or is required), its status line, and the
# bytes per module of the ATmega88 application (cmake/atmega88-image.cmake, cmake/module-sizes.cmake).
find_program(AVR_SIZE_HOST avr-size REQUIRED)
find_program(AVR_NM_HOST avr-nm REQUIRED)
ExternalProject_Add_Step(avr_images atmega88_product
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}/avr-build -DFW_DIR=${FW_OUTPUT_DIR}
          -DREQUIRED=${PSC_REQUIRE_ATMEGA88_IMAGE} -DSIZE=${AVR_SIZE_HOST} -DNM=${AVR_NM_HOST}
          -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/atmega88-image.cmake
  DEPENDEES build
  ALWAYS ON)
# The application on the larger pin-compatible parts, from the same sources: build/fw/pscontrol-<mcu>.elf/
# .hex and psboot-<mcu>.elf/.hex. PSC_PRODUCT_MCU's images also go by the plain names pscontrol.elf/.hex,
# pscontrol_test.elf/.hex and psboot.elf/.hex, which the tests and psctl use (the ATmega168 until the
# ATmega88 image fits; docs/firmware.md).
set(PSC_PRODUCT_MCU atmega168 CACHE STRING "The device of the plain-named images build/fw/pscontrol.hex, psboot.hex")
set(PSC_APP_MCUS atmega168 atmega328p)
set(_app_projects "")
foreach(_mcu IN LISTS PSC_APP_MCUS)
  if(_mcu STREQUAL PSC_PRODUCT_MCU)
    set(_plain ON)
  else()
    set(_plain OFF)
  endif()
  ExternalProject_Add(avr_images_${_mcu}
    SOURCE_DIR ${CMAKE_SOURCE_DIR}/avr
    BINARY_DIR ${CMAKE_BINARY_DIR}/avr-build-${_mcu}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/cmake/avr-gcc.cmake
               -DFW_OUTPUT_DIR=${FW_OUTPUT_DIR}
               -DCMAKE_BUILD_TYPE=MinSizeRel
               -DAVR_MCU=${_mcu}
               -DPSC_PLAIN_NAMES=${_plain}
               -DPSC_WERROR=${PSC_WERROR}
               -DPSC_STAMP=$<TARGET_FILE:psstamp>
    DEPENDS psstamp
    BUILD_ALWAYS ON
    INSTALL_COMMAND "")
  list(APPEND _app_projects avr_images_${_mcu})
endforeach()
add_custom_target(avr_app_images)
add_dependencies(avr_app_images ${_app_projects})

add_subdirectory(lib/pscontrol)
add_subdirectory(lib/psdesign)
add_subdirectory(simavr_harness)
add_subdirectory(tools/psctl)

enable_testing()
add_subdirectory(tests)
