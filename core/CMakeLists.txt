include(VantageStrategies)
vantage_strategy_sources(strategy_sources strategy_list_dir ${CMAKE_CURRENT_SOURCE_DIR}/src)

add_library(vantage_core
  src/block_update.cc
  src/evaluate.cc
  src/geometry.cc
  src/greedy_set.cc
  src/metric.cc
  src/miss_cover.cc
  src/model_config.cc
  src/model_io.cc
  src/navigation/distance_field.cc
  src/navigation/joint_path.cc
  src/navigation/link_body.cc
  src/navigation/link_collision.cc
  src/navigation/navigation_config.cc
  src/navigation/navigation_grid.cc
  src/navigation/path_planner.cc
  src/octomap_file.cc
  src/parameters.cc
  src/partial_model.cc
  src/plan_navigation.cc
  src/planner.cc
  src/reconstructor.cc
  src/registry.cc
  src/robot.cc
  src/robots/arm.cc
  src/robots/chain.cc
  src/robots/composed.cc
  src/robots/drone.cc
  src/robots/link_shapes.cc
  src/robots/mobile_base.cc
  src/robots/robot_kinds.cc
  src/robots/turntable.cc
  src/scan_diagnostics.cc
  src/scan_integration.cc
  src/sensor.cc
  src/session.cc
  src/set_cover.cc
  src/simd/ray_walker.cc
  src/simd/scalar_walk.cc
  src/status.cc
  src/stop_policy.cc
  src/thread_pool.cc
  src/visiting_order.cc
  src/view_scoring.cc
  src/visibility.cc
  src/voxel_query.cc
  src/workspace_grid.cc
  ${strategy_sources}
)
add_library(vantage::core ALIAS vantage_core)
target_include_directories(vantage_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${strategy_list_dir})
target_include_directories(vantage_core SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS} ${GLPK_INCLUDE_DIR})
# The public headers need Eigen only; OctoMap and dynamicEDT3D stay inside.
target_link_libraries(vantage_core
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE octomap octomath dynamicedt3d ${KDL_PARSER_LIBRARY} ${URDFDOM_MODEL_LIBRARY}
          ${KDL_LIBRARY} ${CONSOLE_BRIDGE_LIBRARY} ${OMPL_LIBRARIES} ${FCL_LIBRARY}
          ${ASSIMP_LIBRARY} ${GLPK_LIBRARY})
set_target_properties(vantage_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)
# The AVX-512 walk exists for x86-64 only; robot computers are often ARM boards, where the scalar
# walk runs alone. VANTAGE_AVX512_WALK=OFF leaves it out on x86-64 too (the portable build's test).
if(VANTAGE_AVX512_WALK AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_sources(vantage_core PRIVATE src/simd/avx512_view_walk.cc src/simd/avx512_walk.cc
    src/simd/candidate_rays.cc)
  target_compile_definitions(vantage_core PRIVATE VANTAGE_HAS_AVX512_WALK=1)
else()
  target_compile_definitions(vantage_core PRIVATE VANTAGE_HAS_AVX512_WALK=0)
endif()
vantage_target_options(vantage_core)
# The fast engine and dense integration replicate OctoMap's ray arithmetic rounding for rounding;
# a fused multiply-add would round differently.
target_compile_options(vantage_core PRIVATE -ffp-contract=off)

# An installable library: find_package(vantage) and vantage::core for other projects.
include(CMakePackageConfigHelpers)
install(TARGETS vantage_core EXPORT vantageTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/vantage DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT vantageTargets NAMESPACE vantage::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vantageConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/vantageConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/vantageConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/vantageConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vantage)
