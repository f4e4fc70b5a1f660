add_library(vantage_server_lib
  src/conversions.cc
  src/planner_service.cc
  src/server.cc
  src/server_options.cc
  src/session_store.cc
  src/status_mapping.cc
  src/work_queue.cc
)
add_library(vantage::server ALIAS vantage_server_lib)
target_include_directories(vantage_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vantage_server_lib
  PUBLIC vantage::core vantage::proto gRPC::grpc++ gRPC::grpc++_reflection spdlog::spdlog
         yaml-cpp)
vantage_target_options(vantage_server_lib)

add_executable(vantage-server src/main.cc)
target_link_libraries(vantage-server PRIVATE vantage::server CLI11::CLI11)
vantage_target_options(vantage-server)
