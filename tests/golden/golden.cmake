# Golden traces (docs/testing.md): one CTest per tests/golden/manifest.txt entry replays its
# NAME.golden (pssim --golden-check, or the driver its header names), label "golden"; the checker's own
# failure message; and the cycle and size budgets (budgets.sh against budgets.txt).
set(_golden_dir ${CMAKE_SOURCE_DIR}/tests/golden)

add_executable(golden_upload ${_golden_dir}/golden_upload.cpp)
target_link_libraries(golden_upload PRIVATE pssim)
target_include_directories(golden_upload PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(golden_upload PRIVATE BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(golden_upload avr_images avr_app_images)

add_executable(golden_budgets ${_golden_dir}/golden_budgets.cpp)
target_link_libraries(golden_budgets PRIVATE pssim)
add_dependencies(golden_budgets avr_images avr_app_images)

file(STRINGS ${_golden_dir}/manifest.txt _golden_lines REGEX "^[a-z]")
foreach(_line IN LISTS _golden_lines)
  string(REGEX MATCH "^([^ ]+) +([^ ]+)" _m "${_line}")
  set(_name ${CMAKE_MATCH_1})
  if(CMAKE_MATCH_2 STREQUAL "pssim")
    set(_bin $<TARGET_FILE:pssim_cli>)
  else()
    set(_bin $<TARGET_FILE:${CMAKE_MATCH_2}>)
  endif()
  add_test(NAME golden_${_name} COMMAND ${_bin} --golden-check ${_golden_dir}/${_name}.golden)
  set_tests_properties(golden_${_name} PROPERTIES LABELS golden TIMEOUT 120)
endforeach()

# The checker can fail: one event of a copy altered, --golden-check must exit 4 naming the cycle, both
# events and a function.
add_test(NAME golden_check_reports_an_altered_event
  COMMAND bash ${_golden_dir}/check_fails.sh $<TARGET_FILE:pssim_cli> ${_golden_dir}/shell-bad-input.golden)
set_tests_properties(golden_check_reports_an_altered_event PROPERTIES LABELS golden TIMEOUT 60)

find_program(AVR_SIZE avr-size REQUIRED)
add_test(NAME golden_budgets
  COMMAND bash ${_golden_dir}/budgets.sh check ${CMAKE_BINARY_DIR} ${_golden_dir}/budgets.txt ${AVR_SIZE})
set_tests_properties(golden_budgets PROPERTIES LABELS golden TIMEOUT 300)
# ... and it fails naming the entry that grew (a copy of the table with two budgets lowered)
add_test(NAME golden_budgets_name_what_grew
  COMMAND bash ${_golden_dir}/budgets_fail.sh ${CMAKE_BINARY_DIR} ${_golden_dir}/budgets.txt ${AVR_SIZE})
set_tests_properties(golden_budgets_name_what_grew PROPERTIES LABELS golden TIMEOUT 300)
