# walk_reference: the whole-body controller's CoM reference across MPC plans (modes, fallback).
# Depends on Eigen and walk_lipm only.
add_library(walk_reference com_reference.cc)
target_include_directories(walk_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(walk_reference PUBLIC Eigen3::Eigen walk_lipm)
walk_warnings(walk_reference)

if(WALK_BUILD_TESTS)
  walk_gtest(reference_test SOURCES test/com_reference_test.cc LIBS walk_reference)
endif()
