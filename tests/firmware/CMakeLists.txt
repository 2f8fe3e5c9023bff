# The application firmware (build/fw/pscontrol.elf, ATmega168) in simavr through the harness.
add_executable(firmware_tests test_closed_loop.cpp test_shell.cpp test_store.cpp)
target_link_libraries(firmware_tests PRIVATE pssim pscontrol GTest::gtest_main)
target_include_directories(firmware_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ../support)
target_compile_definitions(firmware_tests PRIVATE FW_IMAGE="${FW_OUTPUT_DIR}/pscontrol.elf"
  FW_TEST_IMAGE="${FW_OUTPUT_DIR}/pscontrol_test.elf" FW_BOOT_IMAGE="${FW_OUTPUT_DIR}/psboot.hex" FW_MCU="atmega168")
add_dependencies(firmware_tests avr_app_images avr_images)
gtest_discover_tests(firmware_tests DISCOVERY_TIMEOUT 30)

add_executable(bench_firmware bench_firmware.cpp)
target_link_libraries(bench_firmware PRIVATE pssim)
target_compile_definitions(bench_firmware PRIVATE FW_IMAGE="${FW_OUTPUT_DIR}/pscontrol.elf" FW_MCU="atmega168")
add_dependencies(bench_firmware avr_app_images)
