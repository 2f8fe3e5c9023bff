# psdesign: host-side design calculations and reference simulations (double precision).
add_library(psdesign STATIC
  design/closed_loop.cpp
  design/reference_laws.cpp
  design/sampling_design.cpp
  design/step_metrics.cpp
  design/ziegler_nichols.cpp)
target_include_directories(psdesign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/design)

add_executable(psctl src/main.cpp src/design_cmd.cpp)
target_link_libraries(psctl PRIVATE psdesign pscontrol)
