# psctl's parts as a library (the unit tests use the parameter-file parser), and the CLI.
add_library(psctl_core STATIC src/design_cmd.cpp src/board_cmd.cpp src/capture.cpp src/capture_cmd.cpp src/device.cpp
                              src/flash_cmd.cpp src/params_cmd.cpp
                              src/eeprom_image_cmd.cpp src/param_file.cpp src/serial_port.cpp src/tune_cmd.cpp)
target_include_directories(psctl_core PUBLIC src)
target_link_libraries(psctl_core PUBLIC psdesign pscontrol)
add_executable(psctl src/main.cpp)
target_link_libraries(psctl PRIVATE psctl_core)
