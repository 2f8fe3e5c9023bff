find_package(GTest REQUIRED)
include(GoogleTest)

# Host unit tests of lib/pscontrol, lib/psapp and the design library.
add_executable(unit_tests
  unit/test_coefficients.cpp
  unit/test_high_gain_clamp.cpp
  unit/test_heating_metrics.cpp
  unit/test_design_tables.cpp
  unit/test_laws_vs_reference.cpp
  unit/test_anti_windup_bumpless.cpp
  unit/test_control_properties.cpp
  unit/test_closed_loop_reference.cpp
  unit/test_psctl_design_cli.cpp
  unit/test_psctl_tune_table2.cpp
  unit/test_psctl_offline_cli.cpp
  unit/test_psctl_hex_image.cpp
  unit/test_psctl_usage_cli.cpp
  unit/test_psctl_reply_decode.cpp
  unit/test_param_table.cpp
  unit/test_eeprom_layout.cpp
  unit/test_identify.cpp
  unit/test_param_file.cpp
  unit/test_protocol_doc.cpp)
target_link_libraries(unit_tests PRIVATE psapp psdesign psctl_core psstudy_core GTest::gtest_main)
target_include_directories(unit_tests PRIVATE support)
target_compile_definitions(unit_tests PRIVATE PSCTL_BIN="$<TARGET_FILE:psctl>" PSC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           PSC_FW_DIR="${FW_OUTPUT_DIR}")
add_dependencies(unit_tests psctl)
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 30)

add_subdirectory(bench)
add_subdirectory(sim)
add_subdirectory(firmware)
include(${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.cmake)  # golden traces and cycle/size budgets (docs/testing.md)

# The integer-only guard of the AVR build: it must reject an image that links soft-float routines, and
# accept the real images.
find_program(AVR_NM avr-nm REQUIRED)
find_program(AVR_SIZE avr-size REQUIRED)
add_test(NAME float_check_rejects_soft_float
  COMMAND ${CMAKE_COMMAND} -DELF=${CMAKE_BINARY_DIR}/avr-build/canary/float_canary.canary -DNM=${AVR_NM}
          -DSIZE=${AVR_SIZE} -DMCU=atmega88 -DREPORT=${CMAKE_BINARY_DIR}/float_canary.size.txt
          -P ${CMAKE_SOURCE_DIR}/cmake/check-avr-image.cmake)
set_tests_properties(float_check_rejects_soft_float PROPERTIES
  PASS_REGULAR_EXPRESSION "__mulsf3.*integer arithmetic only")
add_test(NAME float_check_accepts_bench_image
  COMMAND ${CMAKE_COMMAND} -DELF=${FW_OUTPUT_DIR}/controller_bench.elf -DNM=${AVR_NM}
          -DSIZE=${AVR_SIZE} -DMCU=atmega88 -DREPORT=${CMAKE_BINARY_DIR}/bench.size.txt
          -P ${CMAKE_SOURCE_DIR}/cmake/check-avr-image.cmake)
