find_package(nlohmann_json 3 REQUIRED)
# cpp-httplib (Debian's shared build, with OpenSSL) for the metrics' HTTP listener.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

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
  src/http/http_listener.cc
  src/http/viewer_api.cc
  src/metrics/metrics.cc
  src/metrics/server_metrics.cc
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
  PRIVATE ZLIB::ZLIB zstd OpenSSL::Crypto PkgConfig::CPP_HTTPLIB nlohmann_json::nlohmann_json)
vantage_target_options(vantage_server_lib)

add_executable(vantage-server src/main.cc)
target_link_libraries(vantage-server PRIVATE vantage::server CLI11::CLI11)
vantage_target_options(vantage-server)

# The browser view's files beside the binary (build/server/viewer, where vantage-server looks
# first): the page, its script and Debian's three.js (libjs-three) with its orbit controls.
find_file(VANTAGE_THREE_JS three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH REQUIRED)
find_file(VANTAGE_ORBIT_CONTROLS_JS OrbitControls.js
  PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH REQUIRED)
set(viewer_sources ${CMAKE_CURRENT_SOURCE_DIR}/viewer/index.html
                   ${CMAKE_CURRENT_SOURCE_DIR}/viewer/viewer.js
                   ${VANTAGE_THREE_JS} ${VANTAGE_ORBIT_CONTROLS_JS})
set(viewer_copies)
foreach(source IN LISTS viewer_sources)
  get_filename_component(name ${source} NAME)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${source} ${CMAKE_CURRENT_BINARY_DIR}/viewer/${name}
    DEPENDS ${source}
    COMMENT "Copying the viewer's ${name}")
  list(APPEND viewer_copies ${CMAKE_CURRENT_BINARY_DIR}/viewer/${name})
endforeach()
add_custom_target(vantage_viewer_files ALL DEPENDS ${viewer_copies})
add_dependencies(vantage-server vantage_viewer_files)
