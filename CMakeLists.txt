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
# The product: the ATmega88 images (the MiniMEXLE's chip; docs/firmware.md, "Devices and images"): the
# application build/fw/pscontrol-atmega88.elf/.hex, also as pscontrol.elf/.hex, with its 7104 B limit
# enforced by the linker (a larger image fails the build), its test twin pscontrol_test, psboot-atmega88
# (also psboot.hex), the controller benchmark, the harness probe, the float canary and the size probe.
# The build prints the image's bytes per module (cmake/module-sizes.cmake).
ExternalProject_Add(avr_images
  SOURCE_DIR ${CMAKE_SOURCE_DIR}/avr
  BINARY_DIR ${CMAKE_BINARY_DIR}/avr-build
  CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/cmake/avr-gcc.cmake
             -DFW_OUTPUT_DIR=${FW_OUTPUT_DIR}
             -DCMAKE_BUILD_TYPE=MinSizeRel
             -DPSC_PLAIN_NAMES=ON
             -DPSC_WERROR=${PSC_WERROR}
             -DPSC_STAMP=$<TARGET_FILE:psstamp>
  DEPENDS psstamp
  BUILD_ALWAYS ON
  INSTALL_COMMAND "")
# The same sources on the larger pin-compatible parts: build/fw/pscontrol-<mcu>.elf/.hex and
# psboot-<mcu>.elf/.hex.
set(PSC_APP_MCUS atmega168 atmega328p)
set(_app_projects "")
foreach(_mcu IN LISTS PSC_APP_MCUS)
  ExternalProject_Add(avr_images_${_mcu}
    SOURCE_DIR ${CMAKE_SOURCE_DIR}/avr
    BINARY_DIR ${CMAKE_BINARY_DIR}/avr-build-${_mcu}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/cmake/avr-gcc.cmake
               -DFW_OUTPUT_DIR=${FW_OUTPUT_DIR}
               -DCMAKE_BUILD_TYPE=MinSizeRel
               -DAVR_MCU=${_mcu}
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
add_subdirectory(lib/psapp)
add_subdirectory(lib/psdesign)
add_subdirectory(simavr_harness)
add_subdirectory(tools/psctl)
add_subdirectory(tools/psstudy)

enable_testing()
add_subdirectory(tests)
