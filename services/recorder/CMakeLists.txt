find_package(CLI11 REQUIRED)
add_library(walk_recorder_lib recorder.cc)
walk_warnings(walk_recorder_lib)
target_include_directories(walk_recorder_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_recorder_lib PUBLIC walk_dds walk_dds_json walk_mcap)

add_executable(walk-recorder main.cc)
walk_warnings(walk-recorder)
target_link_libraries(walk-recorder PRIVATE walk_recorder_lib walk_realtime CLI11::CLI11)
install(TARGETS walk-recorder RUNTIME DESTINATION bin)

if(WALK_BUILD_TESTS)
  walk_gtest(walk_recorder_test SOURCES test/recorder_test.cc LIBS walk_recorder_lib walk_test_support LABELS recorder)
endif()
