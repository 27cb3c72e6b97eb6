# walk_plant: the Simbody plant (contact, servos, perturbations, sensors, ground truth).
find_package(CLI11 REQUIRED)
add_library(walk_plant plant.cc)
walk_warnings(walk_plant)
target_include_directories(walk_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_plant PUBLIC walk_robot PRIVATE walk_simbody)

# walk-plant: the plant as the lockstep master of the distributed system.
add_library(walk_plant_service plant_service.cc)
walk_warnings(walk_plant_service)
target_include_directories(walk_plant_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_plant_service PUBLIC walk_plant walk_service)
add_executable(walk-plant plant_main.cc)
target_link_libraries(walk-plant PRIVATE walk_plant_service CLI11::CLI11)
walk_warnings(walk-plant)

if(WALK_BUILD_TESTS)
  walk_gtest(walk_plant_test SOURCES test/plant_test.cc LIBS walk_plant LABELS sim)
  walk_gtest(walk_in_process_test SOURCES test/walk_in_process_test.cc LIBS walk_plant LABELS sim)
  walk_gtest(walk_cop_tracking_plant_test SOURCES test/cop_tracking_test.cc LIBS walk_plant LABELS sim)
  walk_gtest(walk_dynamics_filter_test SOURCES test/dynamics_filter_test.cc LIBS walk_plant LABELS sim)
endif()
