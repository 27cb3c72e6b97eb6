find_package(Threads REQUIRED)
add_executable(walk-sweep main.cc)
target_link_libraries(walk-sweep PRIVATE walk_service walk_plot Threads::Threads)
walk_warnings(walk-sweep)
