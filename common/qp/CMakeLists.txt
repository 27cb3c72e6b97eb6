add_library(walk_qp dense_qp.cc)
target_include_directories(walk_qp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_qp PUBLIC Eigen3::Eigen)
walk_warnings(walk_qp)

if(WALK_BUILD_TESTS)
  walk_gtest(walk_qp_test SOURCES test/dense_qp_test.cc LIBS walk_qp LABELS qp)
  # The solver sources are compiled into this test with EIGEN_RUNTIME_NO_MALLOC so that Eigen
  # checks every allocation on the solve() path.
  walk_gtest(walk_qp_no_malloc_test SOURCES test/no_malloc_test.cc dense_qp.cc
    LIBS Eigen3::Eigen LABELS qp)
  target_include_directories(walk_qp_no_malloc_test PRIVATE ${PROJECT_SOURCE_DIR})
  # eigen_assert carries the check, so NDEBUG is lifted for this test only.
  target_compile_definitions(walk_qp_no_malloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(walk_qp_no_malloc_test PRIVATE -UNDEBUG)
endif()
