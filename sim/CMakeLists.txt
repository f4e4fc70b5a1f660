add_library(vantage_sim
  src/coverage.cc
  src/mesh.cc
  src/objects.cc
  src/range_simulator.cc
)
add_library(vantage::sim ALIAS vantage_sim)
target_include_directories(vantage_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vantage_sim PUBLIC vantage::core PRIVATE assimp::assimp embree)
vantage_target_options(vantage_sim)
