# pssim: the simavr harness library (parts over libsimavr 1.6) and the pssim CLI.
find_package(PkgConfig REQUIRED)
# simavrparts.pc requires gl.pc (Requires.private: simavr gl), so libgl-dev is a build dependency even
# though the harness draws nothing with OpenGL. Say which Debian package is missing, not just "not found".
pkg_check_modules(SIMAVR IMPORTED_TARGET simavr)
pkg_check_modules(SIMAVRPARTS IMPORTED_TARGET simavrparts)
if(NOT SIMAVR_FOUND OR NOT SIMAVRPARTS_FOUND)
  message(FATAL_ERROR "pkg-config cannot resolve simavr/simavrparts (see the 'Package ... not found' line "
          "above). On Debian 12 install: libsimavr-dev libsimavrparts1 libgl-dev pkg-config (./run does).")
endif()
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)  # the LCD picture (Debian: libpng-dev)
add_library(pssim STATIC
  src/adc_feed.cpp
  src/board.cpp
  src/buttons.cpp
  src/device_facts.cpp
  src/eeprom.cpp
  src/fuse_reads.cpp
  src/fuses.cpp
  src/golden_trace.cpp
  src/ihex.cpp
  src/lcd.cpp
  src/lcd_png.cpp
  src/part_chatter.cpp
  src/plant_spec.cpp
  src/pwm_output.cpp
  src/runner.cpp
  src/scenario.cpp
  src/simulator.cpp
  src/uart.cpp
  src/vcd.cpp)
target_include_directories(pssim PUBLIC include)
target_link_libraries(pssim PUBLIC psdesign PkgConfig::SIMAVR PkgConfig::SIMAVRPARTS elf PNG::PNG Threads::Threads util)

add_executable(pssim_cli tools/pssim_main.cpp tools/key_input.cpp tools/lcd_outputs.cpp)
set_target_properties(pssim_cli PROPERTIES OUTPUT_NAME pssim)
target_link_libraries(pssim_cli PRIVATE pssim)

# pssoak: hours of the application image under random input, invariants checked (docs/testing.md)
add_executable(pssoak tools/pssoak_main.cpp soak/soak_commands.cpp soak/soak_ring.cpp soak/soak_run.cpp)
target_include_directories(pssoak PRIVATE soak)
target_link_libraries(pssoak PRIVATE pssim psapp)  # CLI11: header-only
target_compile_definitions(pssoak PRIVATE PSSOAK_DEFAULT_FIRMWARE="${FW_OUTPUT_DIR}/pscontrol.elf")
add_dependencies(pssoak avr_images)
