add_library(vantage_server_lib
  src/call.cc
  src/handlers/answer_size.cc
  src/handlers/create_session.cc
  src/handlers/delete_session.cc
  src/handlers/evaluate_views.cc
  src/handlers/export_model.cc
  src/handlers/get_session.cc
  src/handlers/get_voxels.cc
  src/handlers/import_model.cc
  src/handlers/integrate_scan.cc
  src/handlers/list_methods.cc
  src/handlers/list_sessions.cc
  src/handlers/plan_path.cc
  src/handlers/plan_views.cc
  src/planner_service.cc
  src/request_bytes.cc
  src/server.cc
  src/security/auth.cc
  src/security/tls.cc
  src/server_options.cc
  src/session_store.cc
  src/state/file_io.cc
  src/state/journal.cc
  src/state/session_files.cc
  src/state/state_store.cc
  src/work_queue.cc
)
add_library(vantage::server ALIAS vantage_server_lib)
target_include_directories(vantage_server_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vantage_server_lib
  PUBLIC vantage::core vantage::wire gRPC::grpc++ gRPC::grpc++_reflection spdlog::spdlog
         yaml-cpp
  PRIVATE ZLIB::ZLIB zstd OpenSSL::Crypto)
vantage_target_options(vantage_server_lib)

add_executable(vantage-server src/main.cc)
target_link_libraries(vantage-server PRIVATE vantage::server CLI11::CLI11)
vantage_target_options(vantage-server)
