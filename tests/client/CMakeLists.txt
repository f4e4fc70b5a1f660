add_executable(vantage_client_tests compare_test.cc reconstruction_test.cc robots_sim_test.cc
  truth_plan_test.cc)
target_compile_definitions(vantage_client_tests PRIVATE VANTAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The test starts a server to compare both backends; the client library itself never links it.
target_link_libraries(vantage_client_tests PRIVATE vantage_sim_client vantage::server GTest::gtest GTest::gtest_main)
vantage_target_options(vantage_client_tests)
gtest_discover_tests(vantage_client_tests DISCOVERY_TIMEOUT 60)

add_test(NAME vantage_sim_end_to_end
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vantage_sim_e2e.sh $<TARGET_FILE:vantage-server>
          $<TARGET_FILE:vantage-sim>)
set_tests_properties(vantage_sim_end_to_end PROPERTIES TIMEOUT 300)

# The big-object case (a 5 m dragon at 4 cm): it runs in the quick suite too.
add_test(NAME vantage_sim_big_object
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/big_object.sh $<TARGET_FILE:vantage-sim>)
set_tests_properties(vantage_sim_big_object PROPERTIES TIMEOUT 300)

add_test(NAME load_16_clients_30s
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/load_test.sh $<TARGET_FILE:vantage-server>
          $<TARGET_FILE:vantage-load>)
set_tests_properties(load_16_clients_30s PROPERTIES TIMEOUT 180)
