# walk_msgs (the ROS 2 interface package generated from idl/) and walk-recorder --profile ros2,
# checked with Foxglove's ROS 2 and OMG IDL CDR decoders in node.js.
add_test(NAME ros2_bag_profile
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/work
          ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(ros2_bag_profile PROPERTIES RUN_SERIAL TRUE TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS "integration;ros2;mcap")
