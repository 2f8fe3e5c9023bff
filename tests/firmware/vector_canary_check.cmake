# The application's vector table (bootloader/app_startup.S) ends at the ADC's vector; a handler for a later
# one would never run. The target vector_canary (the application plus ISR(EE_READY_vect),
# avr/tests/vector_canary.cpp) must fail to link, for that reason. Input: BUILD_DIR (the ATmega88 AVR build).
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target vector_canary
                OUTPUT_VARIABLE _out ERROR_VARIABLE _out RESULT_VARIABLE _rc)
if(_rc EQUAL 0)
  message(FATAL_ERROR "FAIL: an application with a handler for vector 22 (EE_READY) linked")
endif()
if(NOT _out MATCHES "multiple definition of `__vector_22'")
  message(FATAL_ERROR "FAIL: the link failed, but not for the vector:\n${_out}")
endif()
message("PASS: a handler beyond the application's vector table is refused by the linker")
