# pssim: the simavr harness library (parts over libsimavr 1.6) and the pssim CLI.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIMAVR REQUIRED IMPORTED_TARGET simavr)
pkg_check_modules(SIMAVRPARTS REQUIRED IMPORTED_TARGET simavrparts)
find_package(Threads REQUIRED)
add_library(pssim STATIC
  src/adc_feed.cpp
  src/board.cpp
  src/eeprom.cpp
  src/fuse_reads.cpp
  src/fuses.cpp
  src/ihex.cpp
  src/plant_spec.cpp
  src/pwm_output.cpp
  src/runner.cpp
  src/scenario.cpp
  src/simulator.cpp
  src/uart.cpp
  src/vcd.cpp)
target_include_directories(pssim PUBLIC include)
target_link_libraries(pssim PUBLIC psdesign PkgConfig::SIMAVR PkgConfig::SIMAVRPARTS elf Threads::Threads util)

add_executable(pssim_cli tools/pssim_main.cpp)
set_target_properties(pssim_cli PROPERTIES OUTPUT_NAME pssim)
target_link_libraries(pssim_cli PRIVATE pssim)
