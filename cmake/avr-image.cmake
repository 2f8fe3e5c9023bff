# Code-size flags for every AVR target, measured on the ATmega88 application (6924 -> 6868 B, avr-size
# text; the bootloader unchanged, controller updates +1 cycle): each one switches off a GCC pass whose
# result is larger on the AVR at -Os (loop-invariant motion, value-range propagation, scalar replacement
# of aggregates, full redundancy elimination), -fira-region=all lets the register allocator work over
# the whole function, -mstrict-X keeps X for pointers with no offset. Set here, not in the toolchain
# file: a build tree caches the toolchain file's flags at its first configure and never sees new ones.
# Tried and no smaller (or larger): -fno-tree-loop-optimize, -fno-inline-small-functions, -fno-ivopts,
# -fno-gcse, -fno-ipa-cp, -fno-split-wide-types, -fno-reorder-blocks, -mrelax/--relax, max-inline params.
add_compile_options(-fno-move-loop-invariants -fno-tree-vrp -fno-ipa-sra -fno-tree-loop-im -fno-tree-fre
                    -fira-region=all -mstrict-X)

# psc_avr_image(<target>): turn an AVR executable into build/fw/<name>.elf/.hex/.map plus an avr-size
# report, and fail the build if the image links any soft-float routine (integer arithmetic only). Call it
# after psc_app_limits() for an application (its descriptor is stamped here), and after setting the
# PSC_PLAIN_NAME property if the image is to be copied to a plain name as well.
function(psc_avr_image target)
  get_target_property(_name ${target} OUTPUT_NAME)
  if(NOT _name)
    set(_name ${target})
  endif()
  set(_dir ${FW_OUTPUT_DIR})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${_name} SUFFIX ".elf"
                        RUNTIME_OUTPUT_DIRECTORY ${_dir})
  target_link_options(${target} PRIVATE "-Wl,-Map=${_dir}/${_name}.map")
  # An application with an image descriptor (psc_app_limits): psstamp writes its length and CRC into the
  # ELF before the .hex is made from it, so both carry them. A new psstamp relinks (and restamps).
  set(_stamp "")
  get_target_property(_descriptor ${target} PSC_IMAGE_DESCRIPTOR)
  if(_descriptor)
    if(NOT PSC_STAMP)
      message(FATAL_ERROR "${target} has an image descriptor but PSC_STAMP is not set: configure the top-level project")
    endif()
    set(_stamp COMMAND ${PSC_STAMP} ${_dir}/${_name}.elf)
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${PSC_STAMP})
  endif()
  add_custom_command(TARGET ${target} POST_BUILD
    ${_stamp}
    COMMAND ${AVR_OBJCOPY} -O ihex --set-start=0 -R .eeprom -R .fuse -R .lock -R .signature ${_dir}/${_name}.elf ${_dir}/${_name}.hex
    COMMAND ${CMAKE_COMMAND} -DELF=${_dir}/${_name}.elf -DNM=${AVR_NM} -DSIZE=${AVR_SIZE}
            -DMCU=${AVR_MCU} -DREPORT=${_dir}/${_name}.size.txt
            -P ${PSC_ROOT}/cmake/check-avr-image.cmake
    VERBATIM)
  # The product device's images also under the plain name (PSC_PLAIN_NAME: pscontrol, psboot): copies,
  # so that both names always hold the same bytes.
  get_target_property(_plain ${target} PSC_PLAIN_NAME)
  if(_plain)
    foreach(_ext elf hex map size.txt)
      add_custom_command(TARGET ${target} POST_BUILD
        COMMAND ${CMAKE_COMMAND} -E copy ${_dir}/${_name}.${_ext} ${_dir}/${_plain}.${_ext} VERBATIM)
    endforeach()
  endif()
endfunction()
