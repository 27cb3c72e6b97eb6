# The one reader of walk recordings shared by the offline analysers (evaluation, robot
# evaluation, report): decoded streams of our topics and the per-tick table.
add_library(walk_recording recording.cc)
walk_warnings(walk_recording)
target_include_directories(walk_recording PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_recording PUBLIC walk_mcap walk_dds)

if(WALK_BUILD_TESTS)
  walk_gtest(walk_recording_test SOURCES test/recording_test.cc LIBS walk_recording LABELS report)
endif()
