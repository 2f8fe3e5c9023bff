# The AVR side, configured by the top-level build as an ExternalProject with cmake/avr-gcc.cmake.
cmake_minimum_required(VERSION 3.16)
project(pscontrol_avr CXX C)

get_filename_component(PSC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
if(NOT FW_OUTPUT_DIR)
  set(FW_OUTPUT_DIR ${CMAKE_BINARY_DIR}/fw)
endif()
include(${PSC_ROOT}/cmake/avr-image.cmake)

add_subdirectory(${PSC_ROOT}/lib/pscontrol ${CMAKE_BINARY_DIR}/pscontrol)

# Cycle and flash benchmark of the five laws, and cross-check of the AVR build against the host build.
add_executable(controller_bench bench/controller_bench.cpp)
target_include_directories(controller_bench PRIVATE ${PSC_ROOT}/tests/bench)
target_link_libraries(controller_bench PRIVATE pscontrol)
psc_avr_image(controller_bench)

# Links floats on purpose (see the file); checked by the test float_check_rejects_soft_float.
add_executable(float_canary tests/float_canary.cpp)
set_target_properties(float_canary PROPERTIES SUFFIX ".elf" RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/canary)

# Test image of the simavr harness (tests/sim).
add_executable(harness_probe ${PSC_ROOT}/tests/sim/firmware/harness_probe.cpp)
psc_avr_image(harness_probe)
