find_package(CLI11 REQUIRED)

# walk-robot-eval: evaluation of a robot run's recording (true support, Fig. 2, estimator).
add_library(walk_robot_eval robot_eval.cc)
walk_warnings(walk_robot_eval)
target_include_directories(walk_robot_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_robot_eval PUBLIC walk_robot walk_service walk_recording walk_plot)
add_executable(walk-robot-eval robot_eval_main.cc)
target_link_libraries(walk-robot-eval PRIVATE walk_robot_eval CLI11::CLI11)
walk_warnings(walk-robot-eval)

if(WALK_BUILD_TESTS)
  walk_gtest(walk_robot_eval_test SOURCES test/robot_eval_test.cc LIBS walk_robot_eval LABELS robot_eval)
endif()
