add_executable(vantage_core_tests
  arm_navigation_test.cc
  dda_test.cc
  engine_equivalence_test.cc
  geometry_test.cc
  greedy_set_test.cc
  integration_test.cc
  miss_cover_test.cc
  metrics_test.cc
  navigation_test.cc
  parameters_test.cc
  partial_model_test.cc
  kept_snapshot_test.cc
  plan_paths_test.cc
  planner_test.cc
  reconstructor_test.cc
  revisit_test.cc
  registration_test.cc
  robots_test.cc
  scan_diagnostics_test.cc
  sensor_robot_test.cc
  strategy_contract_test.cc
  synthesis_test.cc
  thread_pool_test.cc
  two_pass_plan_test.cc
  visibility_test.cc
)
target_link_libraries(vantage_core_tests PRIVATE vantage::core octomap octomath GTest::gmock GTest::gtest GTest::gtest_main)
# White-box tests (dda_test.cc) read core's internal headers too.
target_include_directories(vantage_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                      ${PROJECT_SOURCE_DIR}/core/src)
vantage_target_options(vantage_core_tests)
gtest_discover_tests(vantage_core_tests DISCOVERY_TIMEOUT 60)

# core/ must know nothing of gRPC or protobuf.
add_test(NAME core_has_no_grpc_includes
  COMMAND ${CMAKE_COMMAND} -DMODE=core -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/core
          -P ${PROJECT_SOURCE_DIR}/tests/check_layering.cmake)
# Clients and the wire library never reach into the server.
foreach(layer IN ITEMS client wire)
  add_test(NAME ${layer}_does_not_reach_into_the_server
    COMMAND ${CMAKE_COMMAND} -DMODE=${layer} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/${layer}
            -DSERVER_DIR=${PROJECT_SOURCE_DIR}/server -P ${PROJECT_SOURCE_DIR}/tests/check_layering.cmake)
endforeach()

# The walk-sensitive tests once more on the portable scalar walk, so that on an AVX-512 machine both
# walks run against the reference engine and OctoMap's insertPointCloud.
add_test(NAME engine_and_integration_tests_on_the_scalar_walk
  COMMAND vantage_core_tests --gtest_filter=EngineEquivalence.*:DenseIntegration.*:RayWalks.*:Planner*)
set_tests_properties(engine_and_integration_tests_on_the_scalar_walk PROPERTIES
  ENVIRONMENT VANTAGE_RAY_WALK=scalar)
