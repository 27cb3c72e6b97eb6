# WALK_DISCOVERY_SERVER: processes discover each other through a loopback discovery server.
add_test(NAME discovery_server_recording
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/tests
          ${CMAKE_CURRENT_BINARY_DIR}/work ${PROJECT_SOURCE_DIR}/deploy/qos/walk_discovery_server.xml)
set_tests_properties(discovery_server_recording PROPERTIES RUN_SERIAL TRUE TIMEOUT 120 SKIP_RETURN_CODE 77
  LABELS "integration;dds")
