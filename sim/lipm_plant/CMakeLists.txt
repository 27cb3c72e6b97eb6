find_package(CLI11 REQUIRED)

# walk-lipm: the closed loop on the LIPM without DDS (issue: foundation).
add_executable(walk-lipm walk_lipm_main.cc)
target_link_libraries(walk-lipm PRIVATE walk_lipm walk_scenario walk_plot CLI11::CLI11)
walk_warnings(walk-lipm)
