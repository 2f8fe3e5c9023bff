add_executable(psctl src/main.cpp src/design_cmd.cpp)
target_link_libraries(psctl PRIVATE psdesign pscontrol)
