find_package(CLI11 REQUIRED)

# walk-lipm: the paper on the LIPM alone, no DDS: one walk, the stability and push sweeps, --viability.
add_executable(walk-lipm walk_lipm_main.cc)
find_package(Threads REQUIRED)
target_link_libraries(walk-lipm PRIVATE walk_lipm walk_viability walk_scenario walk_plot CLI11::CLI11 Threads::Threads)
walk_warnings(walk-lipm)
