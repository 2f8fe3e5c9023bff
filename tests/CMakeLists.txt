find_package(GTest REQUIRED)
include(GoogleTest)

# Host unit tests of lib/pscontrol and the design library.
add_executable(unit_tests
  unit/test_coefficients.cpp
  unit/test_design_tables.cpp
  unit/test_laws_vs_reference.cpp
  unit/test_anti_windup_bumpless.cpp
  unit/test_closed_loop_reference.cpp
  unit/test_psctl_design_cli.cpp)
target_link_libraries(unit_tests PRIVATE pscontrol psdesign GTest::gtest_main)
target_compile_definitions(unit_tests PRIVATE PSCTL_BIN="$<TARGET_FILE:psctl>")
add_dependencies(unit_tests psctl)
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 30)

add_subdirectory(bench)
