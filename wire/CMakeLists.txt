# vantage::wire: the proto <-> core conversions, the status mapping (both ways), session ids and
# point packing, channel credentials; what the server and every client share. Depends on core and the proto only.
add_library(vantage_wire
  src/conversions.cc
  src/credentials.cc
  src/error_details.cc
  src/navigation_conversions.cc
  src/robot_conversions.cc
  src/scan_conversions.cc
  src/session_id.cc
  src/status_mapping.cc
  src/voxel_conversions.cc
)
add_library(vantage::wire ALIAS vantage_wire)
target_include_directories(vantage_wire PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_wire PUBLIC vantage::core vantage::proto)
set_target_properties(vantage_wire PROPERTIES POSITION_INDEPENDENT_CODE ON)
vantage_target_options(vantage_wire)
