find_package(CLI11 REQUIRED)

# walk-lipm-plant: the reduced plant of the distributed system.
add_library(walk_lipm_plant lipm_plant.cc)
target_include_directories(walk_lipm_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_lipm_plant PUBLIC walk_service)
walk_warnings(walk_lipm_plant)
add_executable(walk-lipm-plant lipm_plant_main.cc)
target_link_libraries(walk-lipm-plant PRIVATE walk_lipm_plant)
walk_warnings(walk-lipm-plant)
