# walkctl against live processes: walk/echo round trip, status of the recorder, push without a reader,
# echo from the newest sample (and --history) on a running walk (lockstep paced by the clock: it
# runs beside other tests).
add_test(NAME walkctl_commands
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(walkctl_commands PROPERTIES TIMEOUT 180 LABELS "integration;walkctl")
