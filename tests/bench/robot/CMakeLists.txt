if(TARGET benchmark::benchmark AND TARGET walk_robot)
  add_executable(walk_wbc_bench wbc_bench.cc)
  walk_warnings(walk_wbc_bench)
  target_link_libraries(walk_wbc_bench PRIVATE walk_robot benchmark::benchmark)
  # Smoke run in ctest (no timing assertion: figures come from running the bench itself).
  add_test(NAME walk_wbc_bench_smoke COMMAND walk_wbc_bench --benchmark_filter=WbcStep/0 --benchmark_min_time=0.01)
  set_tests_properties(walk_wbc_bench_smoke PROPERTIES LABELS "bench")
endif()
