# The push sweep's results locked in on the robot (issue: perturbation experiments).
if(NOT WALK_BUILD_TESTS OR NOT TARGET walk-plant)
  return()
endif()
add_executable(robot_push_test robot_push_test.cc)
walk_warnings(robot_push_test)
find_package(nlohmann_json REQUIRED)
target_link_libraries(robot_push_test PRIVATE walk_scenario walk_robot_eval nlohmann_json::nlohmann_json GTest::gtest
  GTest::gtest_main)
target_compile_definitions(robot_push_test PRIVATE
  WALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WALK_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  WALK_TEST_OUT_DIR="${CMAKE_BINARY_DIR}/test-out")
set_target_properties(robot_push_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(robot_push_test walk-launch walk-plant walk-wbc walk-mpc walk-estimator walk-planner
  walk-injector walk-recorder walk-lipm)
# Lockstep runs only: beside other tests under ctest -j (tests/integration/robot_system).
gtest_discover_tests(robot_push_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "integration" TIMEOUT 900)
