# Three emulated hosts (network namespaces, veth, bridge, no multicast, discovery server).
add_test(NAME multihost_canonical_walk
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(multihost_canonical_walk PROPERTIES TIMEOUT 240 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
  LABELS "integration;multihost")
