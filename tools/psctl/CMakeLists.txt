add_executable(psctl src/main.cpp src/design_cmd.cpp src/board_cmd.cpp src/capture.cpp src/device.cpp
                     src/param_file.cpp src/serial_port.cpp src/tune_cmd.cpp)
target_link_libraries(psctl PRIVATE psdesign pscontrol)
