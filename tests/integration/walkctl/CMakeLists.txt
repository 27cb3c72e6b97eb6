# walkctl against live processes: walk/echo round trip, status of the recorder, push without a reader,
# echo from the newest sample (and --history) on a running real-time walk.
add_test(NAME walkctl_commands
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(walkctl_commands PROPERTIES RUN_SERIAL TRUE TIMEOUT 180 LABELS "integration;walkctl")
