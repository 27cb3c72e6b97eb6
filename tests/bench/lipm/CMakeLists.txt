if(TARGET benchmark::benchmark AND TARGET walk_lipm)
  add_executable(walk_lipm_bench lipm_bench.cc)
  walk_warnings(walk_lipm_bench)
  target_link_libraries(walk_lipm_bench PRIVATE walk_lipm benchmark::benchmark)
  # Smoke run in ctest (no timing assertion: figures come from running the bench itself).
  add_test(NAME walk_lipm_bench_smoke COMMAND walk_lipm_bench --benchmark_filter=PredictionMatrices/16)
  set_tests_properties(walk_lipm_bench_smoke PROPERTIES LABELS "bench")
endif()
