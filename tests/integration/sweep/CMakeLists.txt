# walk-sweep end to end on the reduced plant (the processes come from the build's bin folder).
if(NOT WALK_BUILD_TESTS)
  return()
endif()
find_package(nlohmann_json REQUIRED)
add_executable(sweep_system_test sweep_system_test.cc)
walk_warnings(sweep_system_test)
target_link_libraries(sweep_system_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(sweep_system_test PRIVATE
  WALK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" WALK_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  WALK_TEST_OUT_DIR="${CMAKE_BINARY_DIR}/test-out")
set_target_properties(sweep_system_test PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
add_dependencies(sweep_system_test walk-sweep walk-launch walk-lipm walk-lipm-plant walk-mpc walk-estimator
  walk-planner walk-injector walk-recorder)
gtest_discover_tests(sweep_system_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 400)
