# walk-recorder killed with SIGKILL leaves a file readable up to its last record; SIGTERM
# stops it cleanly with a summary.
add_test(NAME recorder_kill_and_term
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${CMAKE_BINARY_DIR}/bin ${CMAKE_BINARY_DIR}/tests
          ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(recorder_kill_and_term PROPERTIES RUN_SERIAL TRUE TIMEOUT 120 LABELS "integration;recorder")
