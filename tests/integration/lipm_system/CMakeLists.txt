# Multi-process tests of the system on the reduced plant (the processes come from deploy/).
find_package(nlohmann_json REQUIRED)
if(NOT WALK_BUILD_TESTS)
  return()
endif()
add_executable(lipm_system_test lipm_system_test.cc)
walk_warnings(lipm_system_test)
target_link_libraries(lipm_system_test PRIVATE walk_launcher walk_dds walk_test_support nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(lipm_system_test PRIVATE
  WALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WALK_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  WALK_TEST_OUT_DIR="${CMAKE_BINARY_DIR}/test-out")
set_target_properties(lipm_system_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(lipm_system_test walk-launch walk-lipm walk-lipm-plant walk-mpc walk-estimator walk-planner
  walk-injector walk-recorder walkctl)
# The lockstep walks beside other tests (ctest -j): their outcome waits for each other's ticks,
# not for the clock (bad samples and the control-topic flood included: a flood is still a flood
# at a third of its rate). The rest alone: real time, kills, wall-clock waits, failovers, and the
# malformed floods of a state topic (beside another test at a load average of 15 the recorder
# lost com_state samples to them: README, Known problems).
set(_parallel "*SchemeWalk*:*UnrelatedParticipant*:*BadComState*:*BadPlan*:*ControlTopicFlood*")
gtest_discover_tests(lipm_system_test DISCOVERY_TIMEOUT 60 TEST_FILTER "-${_parallel}"
  PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 300)
gtest_discover_tests(lipm_system_test DISCOVERY_TIMEOUT 60 TEST_FILTER "${_parallel}"
  PROPERTIES LABELS "integration" TIMEOUT 300)
