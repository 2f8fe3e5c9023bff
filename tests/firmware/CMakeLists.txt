# The application firmware (build/fw/pscontrol.elf, ATmega168) in simavr through the harness, and the
# images of every device built from the same sources (test_devices.cpp: pscontrol-<mcu>.elf).
add_executable(firmware_tests test_closed_loop.cpp test_shell.cpp test_store.cpp test_devices.cpp)
target_link_libraries(firmware_tests PRIVATE pssim pscontrol GTest::gtest_main)  # pscontrol: the EEPROM layout
target_include_directories(firmware_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ../support)
target_compile_definitions(firmware_tests PRIVATE FW_IMAGE="${FW_OUTPUT_DIR}/pscontrol.elf"
  FW_TEST_IMAGE="${FW_OUTPUT_DIR}/pscontrol_test.elf" FW_BOOT_IMAGE="${FW_OUTPUT_DIR}/psboot.hex"
  FW_MCU="${PSC_PRODUCT_MCU}" FW_DIR="${FW_OUTPUT_DIR}")
add_dependencies(firmware_tests avr_app_images avr_images)  # avr_images: psboot.hex
gtest_discover_tests(firmware_tests DISCOVERY_TIMEOUT 30)

add_executable(bench_firmware bench_firmware.cpp)
target_link_libraries(bench_firmware PRIVATE pssim)
target_compile_definitions(bench_firmware PRIVATE FW_IMAGE="${FW_OUTPUT_DIR}/pscontrol.elf" FW_MCU="${PSC_PRODUCT_MCU}")
add_dependencies(bench_firmware avr_app_images)

# The ATmega88 product image's status line and the PSC_REQUIRE_ATMEGA88_IMAGE switch (docs/firmware.md).
find_program(AVR_SIZE_TEST avr-size REQUIRED)
find_program(AVR_NM_TEST avr-nm REQUIRED)
add_test(NAME atmega88_image_status_and_switch
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}/avr-build -DFW_DIR=${FW_OUTPUT_DIR}
          -DSIZE=${AVR_SIZE_TEST} -DNM=${AVR_NM_TEST} -DROOT=${CMAKE_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/atmega88_image_status.cmake)
set_tests_properties(atmega88_image_status_and_switch PROPERTIES TIMEOUT 300 RESOURCE_LOCK avr-build)
# The bytes-per-module report (cmake/module-sizes.cmake) on the product image: rows add up to avr-size.
add_test(NAME module_sizes_report_adds_up
  COMMAND ${CMAKE_COMMAND} -DELF=${FW_OUTPUT_DIR}/pscontrol-atmega168.elf -DSIZE=${AVR_SIZE_TEST}
          -DNM=${AVR_NM_TEST} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/module_sizes_check.cmake)
