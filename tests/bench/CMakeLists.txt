# Controller benchmark in simavr (numbers printed, not asserted) that also checks the AVR build's
# outputs against the host build's.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIMAVR REQUIRED IMPORTED_TARGET simavr)
add_executable(bench_controllers bench_controllers.cpp)
# pssim/elf_firmware.hpp only (header-only): the include path, not the harness library
target_include_directories(bench_controllers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           $<TARGET_PROPERTY:pssim,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(bench_controllers PRIVATE pscontrol PkgConfig::SIMAVR elf)
target_compile_definitions(bench_controllers PRIVATE BENCH_ELF="${FW_OUTPUT_DIR}/controller_bench.elf")
add_dependencies(bench_controllers avr_images)
add_test(NAME avr_controllers_match_host COMMAND bench_controllers)
