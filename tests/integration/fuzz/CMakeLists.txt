# libFuzzer targets for the scenario loader and the MCAP reader, built by clang in a separate
# sub-build (project/) and run by ctest: every input of regressions/ (inputs that crashed a target
# once) and WALK_FUZZ_RUNS inputs from libFuzzer seed 1 grown from the committed corpus seeds/
# (the same inputs every run), then optionally WALK_FUZZ_SECONDS from a random seed.
# Without clang++ or its libFuzzer runtime (Debian libclang-rt-14-dev) the tests are skipped.
if(NOT WALK_BUILD_TESTS)
  return()
endif()
option(WALK_FUZZ "build the fuzz targets (clang sub-build) and run them in ctest" ON)
if(NOT WALK_FUZZ)
  return()
endif()
set(WALK_FUZZ_RUNS 20000 CACHE STRING "inputs each fuzz target runs in ctest, from libFuzzer seed 1 (the same every run)")
set(WALK_FUZZ_SECONDS 0 CACHE STRING "seconds of extra fuzzing from a random seed after the fixed runs (0: none)")

find_program(WALK_FUZZ_CLANGXX NAMES clang++ clang++-14 clang++-15 clang++-16)
set(_fuzz_ok FALSE)
if(WALK_FUZZ_CLANGXX)
  # Can clang link a libFuzzer target with the sanitizers?
  set(_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probe)
  file(MAKE_DIRECTORY ${_probe_dir})
  file(WRITE ${_probe_dir}/probe.cc
    "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
  execute_process(
    COMMAND ${WALK_FUZZ_CLANGXX} -fsanitize=fuzzer,address,undefined ${_probe_dir}/probe.cc -o ${_probe_dir}/probe
    RESULT_VARIABLE _probe_rc OUTPUT_QUIET ERROR_VARIABLE _probe_err)
  if(_probe_rc EQUAL 0)
    set(_fuzz_ok TRUE)
  else()
    set(_fuzz_why "clang++ cannot link -fsanitize=fuzzer (install libclang-rt-14-dev): ${_probe_err}")
  endif()
else()
  set(_fuzz_why "clang++ not found (install clang and libclang-rt-14-dev)")
endif()

if(NOT _fuzz_ok)
  message(STATUS "fuzz: ${_fuzz_why}; the fuzz tests are skipped")
  foreach(t scenario mcap)
    add_test(NAME fuzz_${t} COMMAND ${CMAKE_COMMAND} -E echo "SKIPPED: ${_fuzz_why}")
    set_tests_properties(fuzz_${t} PROPERTIES LABELS "fuzz" SKIP_REGULAR_EXPRESSION "SKIPPED")
  endforeach()
  return()
endif()

include(ExternalProject)
set(_fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz-build)
ExternalProject_Add(walk_fuzz_targets
  SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/project
  BINARY_DIR ${_fuzz_bin}
  CMAKE_ARGS -DCMAKE_CXX_COMPILER=${WALK_FUZZ_CLANGXX} -DCMAKE_BUILD_TYPE=Release -DWALK_ROOT=${PROJECT_SOURCE_DIR}
  BUILD_ALWAYS ON
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS ${_fuzz_bin}/scenario_fuzz ${_fuzz_bin}/mcap_fuzz)

# Seed MCAP files, written by our own writer.
add_executable(walk-mcap-fuzz-seed mcap_seed.cc)
walk_warnings(walk-mcap-fuzz-seed)
target_link_libraries(walk-mcap-fuzz-seed PRIVATE walk_mcap)
set_target_properties(walk-mcap-fuzz-seed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

add_custom_target(walk_fuzz ALL DEPENDS walk_fuzz_targets walk-mcap-fuzz-seed)

set(_run ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/work)
add_test(NAME fuzz_scenario
  COMMAND ${_run} ${_fuzz_bin}/scenario_fuzz ${_work}/scenario ${WALK_FUZZ_RUNS}
          --seeds ${PROJECT_SOURCE_DIR}/deploy/scenarios ${CMAKE_CURRENT_SOURCE_DIR}/seeds/scenario
          --regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/scenario
          --dict ${CMAKE_CURRENT_SOURCE_DIR}/scenario.dict --seconds ${WALK_FUZZ_SECONDS})
add_test(NAME fuzz_mcap
  COMMAND ${_run} ${_fuzz_bin}/mcap_fuzz ${_work}/mcap ${WALK_FUZZ_RUNS}
          --seeds ${CMAKE_CURRENT_SOURCE_DIR}/seeds/mcap
          --make-regression ${CMAKE_BINARY_DIR}/tests/walk-mcap-fuzz-seed --nested
          --dict ${CMAKE_CURRENT_SOURCE_DIR}/mcap.dict --seconds ${WALK_FUZZ_SECONDS})
math(EXPR _timeout "${WALK_FUZZ_SECONDS} + 300")
set_tests_properties(fuzz_scenario fuzz_mcap PROPERTIES LABELS "fuzz" TIMEOUT ${_timeout})
