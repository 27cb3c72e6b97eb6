# walk-wbc: the whole-body controller service (walk::robot::WholeBodyController over DDS).
add_library(walk_wbc_service wbc_service.cc)
target_include_directories(walk_wbc_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_wbc_service PUBLIC walk_service walk_robot walk_reference)
walk_warnings(walk_wbc_service)
add_executable(walk-wbc main.cc)
target_link_libraries(walk-wbc PRIVATE walk_wbc_service)
walk_warnings(walk-wbc)
if(WALK_BUILD_TESTS)
  walk_gtest(wbc_service_test SOURCES test/wbc_service_test.cc LIBS walk_wbc_service)
  # Allocation check of the tick's conversions (the controller's own tick: robot_no_alloc_test).
  walk_gtest(wbc_service_no_alloc_test SOURCES test/no_alloc_test.cc LIBS walk_wbc_service walk_alloc_counter)
endif()
