# psstudy: the heating-plant study (docs/heating.md): pssim runs of the real image, their tables and plots.
# CLI11 and nlohmann-json are header-only Debian packages (as for psctl and pssim).
add_library(psstudy_core STATIC src/heating_metrics.cpp src/heating_plan.cpp src/report.cpp)
target_include_directories(psstudy_core PUBLIC src)
target_link_libraries(psstudy_core PUBLIC psdesign)
find_package(Threads REQUIRED)
add_executable(psstudy src/main.cpp)
target_link_libraries(psstudy PRIVATE psstudy_core Threads::Threads)
