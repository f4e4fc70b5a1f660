add_executable(vantage_server_tests
  call_guard_test.cc
  durability_test.cc
  error_details_test.cc
  governance_test.cc
  metrics_test.cc
  paths_service_test.cc
  raw_requests_test.cc
  robots_service_test.cc
  security_test.cc
  service_limits_test.cc
  service_test.cc
  session_sharing_test.cc
  session_store_test.cc
  server_process_test.cc
)
target_link_libraries(vantage_server_tests PRIVATE vantage::server GTest::gmock GTest::gtest GTest::gtest_main
  PkgConfig::CPP_HTTPLIB)
target_include_directories(vantage_server_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_definitions(vantage_server_tests PRIVATE
  VANTAGE_SERVER_BINARY="$<TARGET_FILE:vantage-server>")
add_dependencies(vantage_server_tests vantage-server)
vantage_target_options(vantage_server_tests)
gtest_discover_tests(vantage_server_tests DISCOVERY_TIMEOUT 60)

add_test(NAME readme_lists_the_server_options
  COMMAND ${CMAKE_COMMAND} -DSERVER=$<TARGET_FILE:vantage-server> -DREADME=${PROJECT_SOURCE_DIR}/README.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_options.cmake)
