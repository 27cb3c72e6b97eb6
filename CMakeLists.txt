cmake_minimum_required(VERSION 3.22)
project(wieber_walk VERSION 0.1.0 LANGUAGES C CXX)

# Trajectory-free linear MPC for walking (Wieber, Humanoids 2006) as a distributed system.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(WALK_BUILD_TESTS "Build unit, integration tests and benchmarks" ON)

include(cmake/Warnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

if(WALK_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark QUIET)
  include(GoogleTest)
endif()

# Each part of the tree is optional while the system grows; a part that exists must build.
foreach(dir
    common/qp common/plot common/lipm common/viability common/reference common/scenario common/dds common/mcap common/robot
    common/service
    idl
    services/mpc services/state_estimator services/footstep_planner services/wbc
    services/perturbation_injector services/recorder services/walkctl services/viz services/foxglove_bridge
    sim sim/lipm_plant sim/plant sim/models
    services/tools/recording services/tools/robot_eval services/tools/launcher services/tools/report services/tools/sweep
    services/tools/lipm
    tests/support tests/integration tests/bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
