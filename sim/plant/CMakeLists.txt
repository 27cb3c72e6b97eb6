# walk_plant: the Simbody plant (contact, servos, perturbations, sensors, ground truth).
add_library(walk_plant plant.cc)
walk_warnings(walk_plant)
target_include_directories(walk_plant PUBLIC ${PROJECT_SOURCE_DIR}/sim)
target_link_libraries(walk_plant PUBLIC walk_robot PRIVATE walk_simbody)

if(WALK_BUILD_TESTS)
  walk_gtest(walk_plant_test SOURCES test/plant_test.cc LIBS walk_plant LABELS sim)
endif()
if(WALK_BUILD_TESTS)
  walk_gtest(walk_in_process_test SOURCES test/walk_in_process_test.cc LIBS walk_plant LABELS sim)
endif()
