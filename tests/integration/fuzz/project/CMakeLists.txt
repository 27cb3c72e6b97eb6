# The fuzz targets, built with clang and -fsanitize=fuzzer,address,undefined as their own small
# project (the main build uses g++). WALK_ROOT is the source tree. Sources are compiled from the
# tree, not linked from the main build, so that they carry the coverage instrumentation.
cmake_minimum_required(VERSION 3.16)
project(walk_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT WALK_ROOT)
  message(FATAL_ERROR "walk_fuzz: set -DWALK_ROOT=<source tree>")
endif()
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

set(FUZZ_FLAGS -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
set(WALK_COMMON ${WALK_ROOT}/common)

add_executable(scenario_fuzz ${WALK_ROOT}/tests/integration/fuzz/scenario_fuzz.cc
  ${WALK_COMMON}/scenario/scenario.cc
  ${WALK_COMMON}/lipm/lipm_model.cc ${WALK_COMMON}/lipm/prediction.cc ${WALK_COMMON}/lipm/support.cc
  ${WALK_COMMON}/lipm/preview.cc ${WALK_COMMON}/lipm/mpc.cc ${WALK_COMMON}/lipm/simulate.cc
  ${WALK_COMMON}/lipm/kinematic_limits.cc
  ${WALK_COMMON}/lipm/adaptive.cc
  ${WALK_COMMON}/qp/dense_qp.cc)
target_include_directories(scenario_fuzz PRIVATE ${WALK_ROOT})
target_link_libraries(scenario_fuzz PRIVATE Eigen3::Eigen yaml-cpp)

add_executable(mcap_fuzz ${WALK_ROOT}/tests/integration/fuzz/mcap_fuzz.cc ${WALK_COMMON}/mcap/mcap.cc)
target_include_directories(mcap_fuzz PRIVATE ${WALK_ROOT})

foreach(t scenario_fuzz mcap_fuzz)
  target_compile_options(${t} PRIVATE ${FUZZ_FLAGS})
  target_link_options(${t} PRIVATE ${FUZZ_FLAGS})
endforeach()
