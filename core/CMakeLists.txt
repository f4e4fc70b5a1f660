add_library(vantage_core
  src/geometry.cc
  src/metric.cc
  src/metrics/average_entropy.cc
  src/metrics/fig.cc
  src/metrics/occlusion_aware.cc
  src/metrics/proximity_count.cc
  src/metrics/rear_side_entropy.cc
  src/metrics/rsv.cc
  src/metrics/sig.cc
  src/metrics/unobserved_voxel.cc
  src/metrics/voxel_amount_tradeoff.cc
  src/metrics/vuv.cc
  src/parameters.cc
  src/partial_model.cc
  src/planner.cc
  src/reconstructor.cc
  src/registry.cc
  src/robot.cc
  src/sensor.cc
  src/status.cc
  src/synthesis/frontier_normals.cc
  src/synthesis/random.cc
  src/synthesis/view_sphere.cc
  src/thread_pool.cc
  src/visibility.cc
  src/workspace_grid.cc
)
add_library(vantage::core ALIAS vantage_core)
target_include_directories(vantage_core
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vantage_core
  PUBLIC Eigen3::Eigen octomap octomath Threads::Threads
  PRIVATE dynamicedt3d)
set_target_properties(vantage_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
vantage_target_options(vantage_core)
# The fast engine and dense integration replicate OctoMap's ray arithmetic rounding for rounding;
# a fused multiply-add would round differently.
target_compile_options(vantage_core PRIVATE -ffp-contract=off)
