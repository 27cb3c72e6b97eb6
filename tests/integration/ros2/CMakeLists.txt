# --ros2 naming seen by a ROS 2 node (@foxglove/ros2, npm) in a private network namespace.
add_test(NAME ros2_naming_node
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/work
          ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(ros2_naming_node PROPERTIES RUN_SERIAL TRUE TIMEOUT 400 SKIP_RETURN_CODE 77 LABELS "integration;ros2")
