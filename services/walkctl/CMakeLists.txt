find_package(CLI11 REQUIRED)
add_library(walk_walkctl_lib walkctl.cc)
walk_warnings(walk_walkctl_lib)
target_include_directories(walk_walkctl_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_walkctl_lib PUBLIC walk_idl)

add_executable(walkctl main.cc)
walk_warnings(walkctl)
target_link_libraries(walkctl PRIVATE walk_walkctl_lib walk_dds walk_dds_json CLI11::CLI11)
install(TARGETS walkctl RUNTIME DESTINATION bin)

if(WALK_BUILD_TESTS)
  walk_gtest(walkctl_test SOURCES test/walkctl_test.cc LIBS walk_walkctl_lib LABELS walkctl)
endif()
