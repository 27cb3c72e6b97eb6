# Records known samples with walk-recorder and decodes the MCAP with Foxglove's libraries
# (npm, installed into the build tree).
find_package(CLI11 REQUIRED)
add_executable(walk-mcap-test-publisher test_publisher.cc)
walk_warnings(walk-mcap-test-publisher)
target_link_libraries(walk-mcap-test-publisher PRIVATE walk_dds walk_dds_json CLI11::CLI11)
set_target_properties(walk-mcap-test-publisher PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

add_test(NAME mcap_foxglove_decode
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/work
          ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(mcap_foxglove_decode PROPERTIES RUN_SERIAL TRUE
  TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "integration;mcap"
  ENVIRONMENT "PATH=${CMAKE_BINARY_DIR}/tests:$ENV{PATH}")

# walk-viz's scene in a fresh robot recording, decoded by Foxglove's libraries; the Foxglove
# layout's paths against that recording; the same walk with and without walk-viz.
add_test(NAME mcap_foxglove_viz_scene
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_viz_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/work-viz
          ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(mcap_foxglove_viz_scene PROPERTIES RUN_SERIAL TRUE
  TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS "integration;mcap;viz;robot")
