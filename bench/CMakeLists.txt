add_executable(vantage-bench vantage_bench.cc arm_paths.cc baseline.cc durability.cc heap.cc loop.cc paths.cc ray_stride.cc
  scaling.cc scenes.cc)
# The baseline a full run is compared with (bench/baseline.h).
target_compile_definitions(vantage-bench PRIVATE
  VANTAGE_BENCH_BASELINE="${CMAKE_CURRENT_SOURCE_DIR}/baseline.json")
target_link_libraries(vantage-bench PRIVATE vantage::core vantage::sim vantage::server vantage_sim_client benchmark::benchmark)
vantage_target_options(vantage-bench)

# A smoke run on a small scene: the fast paths must give the plain paths' results. Speed is
# read from the full run (README), never asserted.
if(VANTAGE_BUILD_TESTS)
  add_test(NAME vantage_bench_quick COMMAND vantage-bench --quick --benchmark_min_time=0)
  set_tests_properties(vantage_bench_quick PROPERTIES TIMEOUT 300)
  add_test(NAME vantage_bench_scaling_quick
    COMMAND vantage-bench --scaling --quick --out=${CMAKE_CURRENT_BINARY_DIR}/scaling-quick)
  set_tests_properties(vantage_bench_scaling_quick PROPERTIES TIMEOUT 300)
  add_test(NAME vantage_bench_durability_quick COMMAND vantage-bench --durability --quick)
  add_test(NAME vantage_bench_paths_quick COMMAND vantage-bench --paths --quick)
  add_test(NAME vantage_bench_ray_stride_quick COMMAND vantage-bench --ray-stride --quick)
  set_tests_properties(vantage_bench_ray_stride_quick PROPERTIES TIMEOUT 300)
  set_tests_properties(vantage_bench_paths_quick PROPERTIES TIMEOUT 300)
  set_tests_properties(vantage_bench_durability_quick PROPERTIES TIMEOUT 300)
endif()
