# walk_scenario: YAML scenario files, validated where they enter.
find_package(yaml-cpp REQUIRED)
add_library(walk_scenario scenario.cc)
target_include_directories(walk_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_scenario PUBLIC walk_lipm PRIVATE yaml-cpp)
walk_warnings(walk_scenario)

if(WALK_BUILD_TESTS)
  walk_gtest(scenario_test SOURCES test/scenario_test.cc LIBS walk_scenario
    )
  target_compile_definitions(scenario_test PRIVATE WALK_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
endif()
