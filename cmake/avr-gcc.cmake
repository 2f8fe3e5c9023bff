# Toolchain file for the AVR side: avr-gcc 5.4 from Debian, ATmega88 at 8 MHz.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR avr)
set(CMAKE_C_COMPILER avr-gcc)
set(CMAKE_CXX_COMPILER avr-g++)
set(CMAKE_ASM_COMPILER avr-gcc)
# LTO needs the plugin-aware archiver for static libraries
set(CMAKE_AR avr-gcc-ar CACHE FILEPATH "")
set(CMAKE_RANLIB avr-gcc-ranlib CACHE FILEPATH "")
find_program(AVR_OBJCOPY avr-objcopy REQUIRED)
find_program(AVR_SIZE avr-size REQUIRED)
find_program(AVR_NM avr-nm REQUIRED)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)

set(AVR_MCU atmega88 CACHE STRING "AVR device")
set(AVR_F_CPU 8000000UL CACHE STRING "CPU clock in Hz (MiniMEXLE internal RC)")

# C++14, -Os, no exceptions / RTTI / heap / libstdc++ (avr-gcc ships none). -Werror comes from
# PSC_WERROR (avr/CMakeLists.txt), on in CI and the developers' presets.
# -flto and -mcall-prologues: the whole image must fit 6 KB next to the bootloader. -gdwarf-2 (for the
# bytes-per-module table) is added in avr/CMakeLists.txt: with avr-gcc 5.4's default DWARF version the
# LTO output has no line table, and flags set here are cached by a tree at its first configure.
set(_avr_common "-mmcu=${AVR_MCU} -DF_CPU=${AVR_F_CPU} -Os -Wall -Wextra -ffunction-sections -fdata-sections -flto -mcall-prologues")
set(CMAKE_C_FLAGS_INIT "${_avr_common} -std=gnu11")
set(CMAKE_CXX_FLAGS_INIT "${_avr_common} -std=gnu++14 -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "-mmcu=${AVR_MCU} -x assembler-with-cpp")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-mmcu=${AVR_MCU} -Os -flto -mcall-prologues -Wl,--gc-sections")
