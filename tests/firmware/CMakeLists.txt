# The application firmware (build/fw/pscontrol.elf, the ATmega88 product image) in simavr through the harness, and the
# images of every device built from the same sources (test_devices.cpp: pscontrol-<mcu>.elf).
add_executable(firmware_tests test_closed_loop.cpp test_shell.cpp test_store.cpp test_devices.cpp test_panel.cpp
                              test_random_stream_findings.cpp)  # pssoak's findings, reproduced
target_link_libraries(firmware_tests PRIVATE pssim psapp GTest::gtest_main)  # psapp: the EEPROM layout
target_include_directories(firmware_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ../support)
target_compile_definitions(firmware_tests PRIVATE FW_IMAGE="${FW_OUTPUT_DIR}/pscontrol.elf"
  FW_TEST_IMAGE="${FW_OUTPUT_DIR}/pscontrol_test.elf" FW_BOOT_IMAGE="${FW_OUTPUT_DIR}/psboot.hex"
  FW_MCU="atmega88" FW_DIR="${FW_OUTPUT_DIR}" FW_PANEL_MCU="atmega88")  # the panel's image (test_panel.cpp): the product
add_dependencies(firmware_tests avr_app_images avr_images)  # avr_images: psboot.hex
gtest_discover_tests(firmware_tests DISCOVERY_TIMEOUT 30)

add_executable(bench_firmware bench_firmware.cpp)
target_link_libraries(bench_firmware PRIVATE pssim)
target_compile_definitions(bench_firmware PRIVATE FW_IMAGE="${FW_OUTPUT_DIR}/pscontrol.elf" FW_MCU="atmega88"
  FW_DIR="${FW_OUTPUT_DIR}" FW_PANEL_MCU="atmega88")
add_dependencies(bench_firmware avr_app_images)

# The linker enforces the ATmega88's application limit: the map's text region is 7104 B = 8192 - 1024
# (psboot) - 64 (its validity record's page), and an application that does not fit fails to link.
find_program(AVR_SIZE_TEST avr-size REQUIRED)
find_program(AVR_NM_TEST avr-nm REQUIRED)
add_test(NAME application_limit_is_enforced
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}/avr-build -DMAP=${FW_OUTPUT_DIR}/pscontrol.map
          -P ${CMAKE_CURRENT_SOURCE_DIR}/application_limit_check.cmake)
set_tests_properties(application_limit_is_enforced PROPERTIES TIMEOUT 300 RESOURCE_LOCK avr-build)
# A handler for an interrupt beyond the application's vector table (app_startup.S) is refused at link time.
add_test(NAME unused_vector_handler_is_refused
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}/avr-build
          -P ${CMAKE_CURRENT_SOURCE_DIR}/vector_canary_check.cmake)
set_tests_properties(unused_vector_handler_is_refused PROPERTIES TIMEOUT 300 RESOURCE_LOCK avr-build)
# The bytes-per-module report (cmake/module-sizes.cmake) on the product image: rows add up to avr-size.
add_test(NAME module_sizes_report_adds_up
  COMMAND ${CMAKE_COMMAND} -DELF=${FW_OUTPUT_DIR}/pscontrol-atmega88.elf -DSIZE=${AVR_SIZE_TEST}
          -DNM=${AVR_NM_TEST} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/module_sizes_check.cmake)
