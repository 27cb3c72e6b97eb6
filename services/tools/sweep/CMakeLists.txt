find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
# The decision logic (which fraction next, what the results say), testable without running anything.
add_library(walk_sweep_search search.cc)
target_include_directories(walk_sweep_search PUBLIC ${PROJECT_SOURCE_DIR})
walk_warnings(walk_sweep_search)

add_executable(walk-sweep main.cc)
target_link_libraries(walk-sweep PRIVATE walk_sweep_search walk_launcher walk_service walk_plot nlohmann_json::nlohmann_json
  Threads::Threads)
walk_warnings(walk-sweep)

if(WALK_BUILD_TESTS)
  walk_gtest(walk_sweep_search_test SOURCES test/search_test.cc LIBS walk_sweep_search LABELS sweep)
endif()
