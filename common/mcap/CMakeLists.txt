# walk_mcap: MCAP writer and reader (unchunked writing; no external library, no DDS).
add_library(walk_mcap mcap.cc)
walk_warnings(walk_mcap)
target_include_directories(walk_mcap PUBLIC ${PROJECT_SOURCE_DIR})

if(WALK_BUILD_TESTS)
  walk_gtest(walk_mcap_test SOURCES test/mcap_test.cc LIBS walk_mcap LABELS mcap)
endif()
