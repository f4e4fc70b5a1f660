find_package(nlohmann_json 3 REQUIRED)
add_library(vantage_sim_client
  compare.cc
  flight.cc
  grpc_backend.cc
  in_process_backend.cc
  reconstruction.cc
  robot_setup.cc
  truth_plan.cc
  visible_surface.cc
)
target_include_directories(vantage_sim_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vantage_sim_client
  PUBLIC vantage::core vantage::sim vantage::wire nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)
vantage_target_options(vantage_sim_client)

add_executable(vantage-sim main.cc)
target_link_libraries(vantage-sim PRIVATE vantage_sim_client CLI11::CLI11)
vantage_target_options(vantage-sim)
