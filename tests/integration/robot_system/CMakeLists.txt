# Multi-process tests of the system on the Simbody robot (the processes come from deploy/).
if(NOT WALK_BUILD_TESTS)
  return()
endif()
find_package(nlohmann_json REQUIRED)
add_executable(robot_system_test robot_system_test.cc)
walk_warnings(robot_system_test)
target_link_libraries(robot_system_test PRIVATE walk_robot_eval walk_dds walk_test_support nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(robot_system_test PRIVATE
  WALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WALK_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  WALK_TEST_OUT_DIR="${CMAKE_BINARY_DIR}/test-out")
set_target_properties(robot_system_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(robot_system_test walk-launch walk-plant walk-wbc walk-mpc walk-estimator walk-planner
  walk-injector walk-recorder walk-robot-eval walk-lipm)
# ctest -j (deploy/test.sh): lockstep runs wait for each other's ticks, not for the clock, so two
# side by side on two cores are as right as one alone and nearly twice the throughput; the tests
# with a real-time run, a failover or a wall-clock wait run alone (RUN_SERIAL).
set(_serial "*RealTime*:*HotStandby*:*MpcLoss*:*LockstepWaitsForAStoppedMpc*")
gtest_discover_tests(robot_system_test DISCOVERY_TIMEOUT 60 TEST_FILTER "${_serial}"
  PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 400)
gtest_discover_tests(robot_system_test DISCOVERY_TIMEOUT 60 TEST_FILTER "-${_serial}"
  PROPERTIES LABELS "integration" TIMEOUT 400)
# walk-compare-com A.mcap B.mcap: the largest ground-truth CoM difference of two robot runs.
add_executable(walk-compare-com compare_com_main.cc)
walk_warnings(walk-compare-com)
target_link_libraries(walk-compare-com PRIVATE walk_mcap walk_dds walk_service Eigen3::Eigen)
set_target_properties(walk-compare-com PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
