# walk_viability: the physical push limit of the LIPM by linear programming (GLPK). Depends on
# walk_lipm (Eigen only) and GLPK; no DDS.
find_path(GLPK_INCLUDE_DIR glpk.h)
find_library(GLPK_LIBRARY NAMES glpk)
if(NOT GLPK_INCLUDE_DIR OR NOT GLPK_LIBRARY)
  message(FATAL_ERROR "GLPK not found (glpk.h, libglpk): install libglpk-dev (deploy/install-deps.sh)")
endif()
add_library(walk_viability viability.cc)
target_include_directories(walk_viability PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(walk_viability SYSTEM PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(walk_viability PUBLIC walk_lipm PRIVATE ${GLPK_LIBRARY})
walk_warnings(walk_viability)

if(WALK_BUILD_TESTS)
  walk_gtest(viability_test SOURCES test/viability_test.cc test/adaptive_limit_test.cc LIBS walk_viability)
endif()
