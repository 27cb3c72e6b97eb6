# The live Foxglove bridge (walk-foxglove-bridge) seen by Foxglove's own WebSocket client
# (@foxglove/ws-protocol in node.js, npm, installed into the build tree).
add_test(NAME foxglove_live_bridge
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_live_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/work
          ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(foxglove_live_bridge PROPERTIES RUN_SERIAL TRUE TIMEOUT 400 LABELS "integration;foxglove")

# The same lockstep walk with the bridge, a slow and a disconnecting client, and without the
# bridge: the same CoM at every tick to 1e-9 m.
add_test(NAME foxglove_bridge_lockstep
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_lockstep_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/work-lockstep
          ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/tests)
set_tests_properties(foxglove_bridge_lockstep PROPERTIES RUN_SERIAL TRUE TIMEOUT 600 LABELS "integration;foxglove;robot")

# The bridge alone: the protocol's refusals and status answers, a port in use, SIGTERM; a walk
# whose bridge is killed goes on.
add_test(NAME foxglove_bridge_protocol
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_protocol_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/work-protocol
          ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(foxglove_bridge_protocol PROPERTIES RUN_SERIAL TRUE TIMEOUT 300 LABELS "integration;foxglove")
