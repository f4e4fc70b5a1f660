include(GoogleTest)

add_subdirectory(core)
if(TARGET vantage_sim)
  add_subdirectory(sim)
endif()
if(VANTAGE_BUILD_SERVER)
  add_subdirectory(server)
  add_subdirectory(fuzz)
  if(VANTAGE_BUILD_CLIENT)
    add_subdirectory(python)
    add_subdirectory(go)
    add_subdirectory(client)
    add_subdirectory(replicas)
    if(TARGET vantage_ros_bridge)
      add_subdirectory(ros)
    endif()
  endif()
endif()

# vantage-sim builds without the server and without the AVX-512 walk (a build of its own).
if(VANTAGE_BUILD_CLIENT)
  add_test(NAME vantage_sim_builds_without_server_or_avx512
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build/portable_client_build.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(vantage_sim_builds_without_server_or_avx512 PROPERTIES TIMEOUT 1200)
endif()

# The core installs with a package config that an outside project finds and links.
add_test(NAME outside_project_uses_the_installed_core
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_and_use.sh ${CMAKE_BINARY_DIR}
          ${PROJECT_SOURCE_DIR})
set_tests_properties(outside_project_uses_the_installed_core PROPERTIES TIMEOUT 300)
