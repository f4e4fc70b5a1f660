# Clients of the service: they use the wire library, never server code.
add_subdirectory(python)
add_subdirectory(sim)
add_subdirectory(load)
# The ROS 1 bridge and the simulated robot over ROS, when Debian's ROS packages are there.
if(VANTAGE_BUILD_ROS)
  add_subdirectory(ros)
endif()
