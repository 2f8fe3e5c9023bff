# The libFuzzer targets (docs/testing.md): a project of its own, built with Debian's clang by
# `./run fuzz` / `./run fuzz-smoke` (tests/fuzz/run_fuzz.sh) into build-fuzz/. It compiles only the
# parsers under test, from the same sources as the firmware and the host tools, with ASan + UBSan and
# libFuzzer's coverage; nothing of the main build is needed.
cmake_minimum_required(VERSION 3.16)
project(pscontrol_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Every object instrumented (coverage for libFuzzer, ASan, UBSan that stops at the first fault); the
# fuzzer's main() is linked into the targets only.
add_compile_options(-Wall -Wextra -Werror -fno-omit-frame-pointer
                    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all)
add_link_options(-fsanitize=fuzzer,address,undefined)

# The sources under test, each library from its own directory's files (the lists are short and fixed).
add_library(fz_psapp STATIC ${ROOT}/lib/psapp/src/param_table.cpp ${ROOT}/lib/psapp/src/eeprom_layout.cpp
                            ${ROOT}/lib/pscontrol/src/params.cpp)
target_include_directories(fz_psapp PUBLIC ${ROOT}/lib/psapp/include ${ROOT}/lib/pscontrol/include)

add_library(fz_psctl STATIC ${ROOT}/tools/psctl/src/param_file.cpp ${ROOT}/tools/psctl/src/reply_decode.cpp
                            ${ROOT}/tools/psctl/src/hex_image.cpp)
target_include_directories(fz_psctl PUBLIC ${ROOT}/tools/psctl/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(fz_psctl PUBLIC fz_psapp)
# hex_image.cpp includes the chip table psctl's CMakeLists generates from bootloader/CMakeLists.txt;
# app_area() is not fuzzed, so one row is enough to compile it.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/boot_parts.inc
     "// tests/fuzz/CMakeLists.txt: app_area() is not fuzzed\nconstexpr unsigned kBootBytes = 1024;\n"
     "constexpr BootPart kBootParts[] = {{\"atmega88\", 8192, 64}};\n")

# pssim's text parsers need only their headers; the ELF target needs the simulator and libsimavr.
add_library(fz_pssim_text STATIC ${ROOT}/simavr_harness/src/scenario.cpp ${ROOT}/simavr_harness/src/ihex.cpp)
target_include_directories(fz_pssim_text PUBLIC ${ROOT}/simavr_harness/include)

function(fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

fuzz_target(fuzz_param fz_psapp)
fuzz_target(fuzz_eeprom fz_psapp)
fuzz_target(fuzz_param_file fz_psctl)
fuzz_target(fuzz_reply fz_psctl)
fuzz_target(fuzz_psctl_hex fz_psctl)
fuzz_target(fuzz_scenario fz_pssim_text)
fuzz_target(fuzz_pssim_ihex fz_pssim_text fz_psctl)

# The simulator itself (the ELF/HEX loading) over Debian's libsimavr and libelf, as simavr_harness does.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIMAVR REQUIRED IMPORTED_TARGET simavr)
add_library(fz_pssim_sim STATIC ${ROOT}/simavr_harness/src/simulator.cpp ${ROOT}/simavr_harness/src/fuse_reads.cpp
                                ${ROOT}/simavr_harness/src/device_facts.cpp ${ROOT}/simavr_harness/src/fuses.cpp)
target_include_directories(fz_pssim_sim PUBLIC ${ROOT}/simavr_harness/include ${ROOT}/simavr_harness/src)
target_link_libraries(fz_pssim_sim PUBLIC fz_pssim_text PkgConfig::SIMAVR elf)
fuzz_target(fuzz_elf fz_pssim_sim)

# The firmware's shell (avr/app/shell.cpp) for the host: its drivers and the modules it calls are the
# stand-ins in shell_host/ (avr-libc's headers included), the parameter table is lib/psapp's.
add_executable(fuzz_shell fuzz_shell.cpp ${ROOT}/avr/app/shell.cpp shell_host/shell_stubs.cpp)
target_include_directories(fuzz_shell PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/shell_host ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(fuzz_shell PRIVATE -include ${CMAKE_CURRENT_SOURCE_DIR}/shell_host/prelude.h)
target_link_libraries(fuzz_shell PRIVATE fz_psapp)
