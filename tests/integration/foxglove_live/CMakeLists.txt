# The live Foxglove bridge (walk-foxglove-bridge) seen by Foxglove's own WebSocket client
# (@foxglove/ws-protocol in node.js, npm, installed into the build tree).
add_test(NAME foxglove_live_bridge
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_live_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/work
          ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(foxglove_live_bridge PROPERTIES TIMEOUT 400 LABELS "integration;foxglove")
