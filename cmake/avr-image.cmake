# psc_avr_image(<target>): turn an AVR executable into build/fw/<name>.elf/.hex/.map plus an avr-size
# report, and fail the build if the image links any soft-float routine (integer arithmetic only).
function(psc_avr_image target)
  get_target_property(_name ${target} OUTPUT_NAME)
  if(NOT _name)
    set(_name ${target})
  endif()
  set(_dir ${FW_OUTPUT_DIR})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${_name} SUFFIX ".elf"
                        RUNTIME_OUTPUT_DIRECTORY ${_dir})
  target_link_options(${target} PRIVATE "-Wl,-Map=${_dir}/${_name}.map")
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${AVR_OBJCOPY} -O ihex --set-start=0 -R .eeprom -R .fuse -R .lock -R .signature ${_dir}/${_name}.elf ${_dir}/${_name}.hex
    COMMAND ${CMAKE_COMMAND} -DELF=${_dir}/${_name}.elf -DNM=${AVR_NM} -DSIZE=${AVR_SIZE}
            -DMCU=${AVR_MCU} -DREPORT=${_dir}/${_name}.size.txt
            -P ${PSC_ROOT}/cmake/check-avr-image.cmake
    VERBATIM)
endfunction()
