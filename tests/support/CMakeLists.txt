# walk_test_support: helpers only tests and benchmarks use (never linked into a walk-* program).
add_library(walk_test_support test_domain.cc)
walk_warnings(walk_test_support)
target_include_directories(walk_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_test_support PUBLIC walk_dds)

# walk_alloc_counter: counting replacements of operator new/delete and the C allocation
# functions (alloc_counter.hpp), for the allocation checks of the loops. An object library, so
# that the replacements are linked into the test executable itself.
add_library(walk_alloc_counter OBJECT alloc_counter.cc)
walk_warnings(walk_alloc_counter)
target_include_directories(walk_alloc_counter PUBLIC ${PROJECT_SOURCE_DIR})
if(WALK_BUILD_TESTS)
  walk_gtest(alloc_counter_test SOURCES test/alloc_counter_test.cc LIBS walk_alloc_counter Eigen3::Eigen)
endif()
