find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_library(walk_plot figure.cc)
target_include_directories(walk_plot PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_plot PUBLIC PkgConfig::CAIRO)
walk_warnings(walk_plot)

if(WALK_BUILD_TESTS)
  walk_gtest(walk_plot_test SOURCES test/figure_test.cc LIBS walk_plot LABELS plot)
endif()

add_executable(walk_plot_demo plot_demo.cc)
target_link_libraries(walk_plot_demo PRIVATE walk_plot)
walk_warnings(walk_plot_demo)
