add_executable(vantage_core_tests
  engine_equivalence_test.cc
  integration_test.cc
  metrics_test.cc
  parameters_test.cc
  partial_model_test.cc
  planner_test.cc
  reconstructor_test.cc
  registration_test.cc
  sensor_robot_test.cc
  strategy_contract_test.cc
  synthesis_test.cc
  thread_pool_test.cc
  visibility_test.cc
)
target_link_libraries(vantage_core_tests PRIVATE vantage::core GTest::gmock GTest::gtest GTest::gtest_main)
target_include_directories(vantage_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
vantage_target_options(vantage_core_tests)
gtest_discover_tests(vantage_core_tests DISCOVERY_TIMEOUT 60)

# core/ must know nothing of gRPC or protobuf.
add_test(NAME core_has_no_grpc_includes
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${PROJECT_SOURCE_DIR}/core
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_core_includes.cmake)
