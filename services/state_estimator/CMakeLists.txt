add_library(walk_estimator_service estimator.cc robot_source.cc)
target_include_directories(walk_estimator_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_estimator_service PUBLIC walk_service walk_robot)
walk_warnings(walk_estimator_service)
add_executable(walk-estimator main.cc)
target_link_libraries(walk-estimator PRIVATE walk_estimator_service)
walk_warnings(walk-estimator)
if(WALK_BUILD_TESTS)
  walk_gtest(robot_source_test SOURCES test/robot_source_test.cc LIBS walk_estimator_service walk_plant)
  # Allocation check of the estimator's tick, and the plant's step measured, on a walking robot.
  walk_gtest(estimator_no_alloc_test SOURCES test/no_alloc_test.cc
    LIBS walk_estimator_service walk_plant walk_reference walk_alloc_counter)
endif()
