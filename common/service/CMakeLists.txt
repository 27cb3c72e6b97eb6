# walk_service: what every service process shares, one header per purpose: process.hpp (signals,
# command line, exit code), lifecycle.hpp (states on system/status), convert.hpp (messages <-> LIPM
# core), validate.hpp (incoming samples), matching.hpp (peers, secure matching, flow control).
# Services depend on common/, never on each other.
find_package(CLI11 REQUIRED)
# walk_realtime: SCHED_FIFO, locked memory, CPU affinity (POSIX only; the recorder uses it too).
add_library(walk_realtime realtime.cc)
target_include_directories(walk_realtime PUBLIC ${PROJECT_SOURCE_DIR})
walk_warnings(walk_realtime)
add_library(walk_service process.cc lifecycle.cc convert.cc validate.cc matching.cc control_gate.cc)
target_include_directories(walk_service PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(walk_service PUBLIC walk_realtime walk_lipm walk_scenario walk_dds CLI11::CLI11 Threads::Threads)
walk_warnings(walk_service)

if(WALK_BUILD_TESTS)
  walk_gtest(service_test SOURCES test/service_test.cc test/control_gate_test.cc LIBS walk_service)
  walk_gtest(service_lifecycle_test SOURCES test/lifecycle_test.cc LIBS walk_service walk_test_support LABELS dds)
endif()
