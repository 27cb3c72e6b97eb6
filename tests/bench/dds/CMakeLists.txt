# Lockstep round trip between two processes over walk_dds (not part of ctest: it measures).
add_executable(walk_dds_pingpong pingpong.cc)
walk_warnings(walk_dds_pingpong)
target_link_libraries(walk_dds_pingpong PRIVATE walk_dds walk_test_support)
set_target_properties(walk_dds_pingpong PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
