# psdesign: host-only design calculations, plant models, reference simulations and step metrics
# (double precision, Eigen). Used by psctl, the simavr harness and the tests; never by the AVR side.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(psdesign STATIC
  src/closed_loop.cpp
  src/heater_plant.cpp
  src/identify.cpp
  src/linear_plant.cpp
  src/rc_plant.cpp
  src/reference_laws.cpp
  src/sampling_design.cpp
  src/step_metrics.cpp
  src/ziegler_nichols.cpp)
target_include_directories(psdesign PUBLIC include)
target_link_libraries(psdesign PUBLIC Eigen3::Eigen)
