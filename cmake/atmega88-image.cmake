# Run by the top-level build after the ATmega88 build (avr-build): links the ATmega88 product image
# build/fw/pscontrol-atmega88.elf/.hex (target pscontrol_fw there, the 7104 B application limit enforced
# by the linker: psc_app_limits) and prints one status line,
#   ATmega88 image: N B of 7104 B — fits (M B free)      or
#   ATmega88 image: N B of 7104 B — does not fit yet (M B over)
# N is the linker's own count (text + data, with the image descriptor). An image that does not fit fails
# the build only if REQUIRED (PSC_REQUIRE_ATMEGA88_IMAGE); otherwise no stale pscontrol-atmega88.* is left
# behind. Then the bytes per module (cmake/module-sizes.cmake) of the image, or of the size probe
# while the image does not fit: build/fw/<image>.modules.txt and a short table.
# Inputs: BUILD_DIR FW_DIR REQUIRED SIZE NM ROOT.
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target pscontrol_fw
                OUTPUT_VARIABLE _out ERROR_VARIABLE _out RESULT_VARIABLE _rc)
# the limit bootloader/CMakeLists.txt computed (PSC_APP_LIMIT), written by avr/CMakeLists.txt
file(READ ${BUILD_DIR}/psc_app_limit.txt _limit)
string(STRIP "${_limit}" _limit)
set(_image ${FW_DIR}/pscontrol-atmega88.elf)
if(_rc EQUAL 0)
  execute_process(COMMAND ${SIZE} -A ${_image} OUTPUT_VARIABLE _sz)
  string(REGEX MATCH "\n\\.text +([0-9]+)" _t "${_sz}")
  set(_text ${CMAKE_MATCH_1})
  set(_data 0)
  if(_sz MATCHES "\n\\.data +([0-9]+)")
    set(_data ${CMAKE_MATCH_1})
  endif()
  math(EXPR _n "${_text} + ${_data}")
  math(EXPR _free "${_limit} - ${_n}")
  message(STATUS "ATmega88 image: ${_n} B of ${_limit} B — fits (${_free} B free): build/fw/pscontrol-atmega88.hex")
  set(_report ${_image})
elseif(_out MATCHES "region `text' overflowed by ([0-9]+) bytes")
  set(_over ${CMAKE_MATCH_1})
  math(EXPR _n "${_limit} + ${_over}")
  set(_line "ATmega88 image: ${_n} B of ${_limit} B — does not fit yet (${_over} B over)")
  if(REQUIRED)
    message("${_out}")
    message(FATAL_ERROR "${_line}; PSC_REQUIRE_ATMEGA88_IMAGE is ON")
  endif()
  message(STATUS "${_line}; not linked (PSC_REQUIRE_ATMEGA88_IMAGE=ON makes this an error)")
  file(GLOB _stale ${FW_DIR}/pscontrol-atmega88.*)
  if(_stale)
    file(REMOVE ${_stale})
  endif()
  set(_report ${FW_DIR}/pscontrol-sizeprobe.elf)
else()
  message("${_out}")
  message(FATAL_ERROR "building the ATmega88 product image failed (not for its size)")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -DELF=${_report} -DNM=${NM} -DROOT=${ROOT} -DLIMIT=${_limit}
                -P ${ROOT}/cmake/module-sizes.cmake RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "the module size report of ${_report} failed")
endif()
