# walk_test_support: helpers only tests and benchmarks use (never linked into a walk-* program).
add_library(walk_test_support test_domain.cc)
walk_warnings(walk_test_support)
target_include_directories(walk_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_test_support PUBLIC walk_dds)
