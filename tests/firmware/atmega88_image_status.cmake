# The ATmega88 product image's status line and switch (cmake/atmega88-image.cmake, docs/firmware.md):
#  - the line's byte count is the real image's: the size probe's text + data plus the 8-byte image
#    descriptor (the probe is the same objects without it);
#  - while it does not fit, the linker refuses the image ("region `text' overflowed") and the switch
#    PSC_REQUIRE_ATMEGA88_IMAGE=ON turns that into a failed build, OFF into a status line; once it fits,
#    the image exists and the switch passes.
# Inputs: the same as atmega88-image.cmake (BUILD_DIR FW_DIR SIZE NM ROOT).
set(_args -DBUILD_DIR=${BUILD_DIR} -DFW_DIR=${FW_DIR} -DSIZE=${SIZE} -DNM=${NM} -DROOT=${ROOT}
          -P ${ROOT}/cmake/atmega88-image.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} -DREQUIRED=OFF ${_args} OUTPUT_VARIABLE _out ERROR_VARIABLE _out
                RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "FAIL: with the switch off the step must not fail:\n${_out}")
endif()
if(NOT _out MATCHES "ATmega88 image: ([0-9]+) B of ([0-9]+) B — (fits|does not fit yet)")
  message(FATAL_ERROR "FAIL: no status line:\n${_out}")
endif()
set(_n ${CMAKE_MATCH_1})
set(_limit ${CMAKE_MATCH_2})
set(_state "${CMAKE_MATCH_3}")
if(NOT _limit EQUAL 7104)
  message(FATAL_ERROR "FAIL: limit ${_limit}, the ATmega88's is 8192 - 1024 - 64 = 7104")
endif()
execute_process(COMMAND ${SIZE} -A ${FW_DIR}/pscontrol-sizeprobe.elf OUTPUT_VARIABLE _sz)
string(REGEX MATCH "\n\\.text +([0-9]+)" _t "${_sz}")
set(_text ${CMAKE_MATCH_1})
string(REGEX MATCH "\n\\.data +([0-9]+)" _d "${_sz}")
math(EXPR _probe "${_text} + ${CMAKE_MATCH_1} + 8")
if(NOT _n EQUAL _probe)
  message(FATAL_ERROR "FAIL: the status line says ${_n} B, the probe + descriptor is ${_probe} B")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -DREQUIRED=ON ${_args} OUTPUT_VARIABLE _out2 ERROR_VARIABLE _out2
                RESULT_VARIABLE _rc2)
if(_state STREQUAL "fits")
  if(NOT EXISTS ${FW_DIR}/pscontrol-atmega88.hex OR NOT _rc2 EQUAL 0)
    message(FATAL_ERROR "FAIL: the image fits but was not made, or the switch failed:\n${_out2}")
  endif()
else()
  math(EXPR _over "${_n} - 7104")
  if(_rc2 EQUAL 0 OR NOT _out2 MATCHES "region `text' overflowed by ${_over} bytes")
    message(FATAL_ERROR "FAIL: PSC_REQUIRE_ATMEGA88_IMAGE=ON must fail with the linker's overflow:\n${_out2}")
  endif()
  if(EXISTS ${FW_DIR}/pscontrol-atmega88.hex)
    message(FATAL_ERROR "FAIL: a pscontrol-atmega88.hex that does not fit was left behind")
  endif()
endif()
message("PASS: ATmega88 image ${_n} B of 7104 B (${_state}); probe + descriptor ${_probe} B")
