# walk_lipm: the cart-table model, prediction matrices, preview control, support schedules and the
# three MPC schemes. Depends on Eigen and walk_qp only.
set(WALK_LIPM_SOURCES lipm_model.cc prediction.cc support.cc preview.cc mpc.cc simulate.cc kinematic_limits.cc adaptive.cc)
add_library(walk_lipm ${WALK_LIPM_SOURCES})
target_include_directories(walk_lipm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_lipm PUBLIC Eigen3::Eigen walk_qp)
walk_warnings(walk_lipm)

if(WALK_BUILD_TESTS)
  walk_gtest(lipm_test
    SOURCES test/prediction_test.cc test/preview_test.cc test/support_test.cc test/mpc_test.cc
            test/independent_test.cc test/adaptive_test.cc
    LIBS walk_lipm)
  # Allocation check: the MPC step and the QP solve compiled with Eigen's malloc guard, from source.
  get_target_property(_qp_sources walk_qp SOURCES)
  get_target_property(_qp_dir walk_qp SOURCE_DIR)
  set(_qp_abs)
  foreach(s ${_qp_sources})
    if(IS_ABSOLUTE ${s})
      list(APPEND _qp_abs ${s})
    else()
      list(APPEND _qp_abs ${_qp_dir}/${s})
    endif()
  endforeach()
  walk_gtest(lipm_no_malloc_test SOURCES test/no_malloc_test.cc ${WALK_LIPM_SOURCES} ${_qp_abs}
    LIBS Eigen3::Eigen)
  target_include_directories(lipm_no_malloc_test PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(lipm_no_malloc_test PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(lipm_no_malloc_test PRIVATE -UNDEBUG)
endif()
