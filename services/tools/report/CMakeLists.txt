find_package(CLI11 REQUIRED)
add_library(walk_report_lib report.cc)
walk_warnings(walk_report_lib)
target_include_directories(walk_report_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_report_lib PUBLIC walk_recording walk_dds walk_dds_json)

add_executable(walk-report main.cc)
walk_warnings(walk-report)
target_link_libraries(walk-report PRIVATE walk_report_lib CLI11::CLI11)
# --plot needs the plotting library (common/plot), when it is part of the tree.
if(TARGET walk_plot)
  target_link_libraries(walk-report PRIVATE walk_plot)
  target_compile_definitions(walk-report PRIVATE WALK_REPORT_HAVE_PLOT)
endif()
install(TARGETS walk-report RUNTIME DESTINATION bin)

if(WALK_BUILD_TESTS)
  walk_gtest(walk_report_test SOURCES test/report_test.cc LIBS walk_report_lib LABELS report)
endif()

# walk-figures: Figs. 5, 6, 8, 9 side by side (LIPM, robot impulse, robot impactor).
if(TARGET walk_plot)
  add_executable(walk-figures figures_main.cc)
  walk_warnings(walk-figures)
  target_link_libraries(walk-figures PRIVATE walk_plot walk_service walk_scenario walk_lipm CLI11::CLI11)
  install(TARGETS walk-figures RUNTIME DESTINATION bin)
endif()
