# walk-launch interrupted (Ctrl-C): SIGTERM to every child, SIGKILL after 5 s, exit 130, no
# process and no shared-memory segment of the run left.
add_test(NAME launcher_interrupt
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(launcher_interrupt PROPERTIES TIMEOUT 120 LABELS "integration;launcher" RUN_SERIAL TRUE
  ENVIRONMENT "WALK_BUILD_DIR=${CMAKE_BINARY_DIR}")
