# vantage_ros_bridge and vantage_sim_robot: ROS 1 nodes from Debian's ROS packages (found with
# pkg-config, no catkin workspace). The ROS-facing files are C++17, since Debian's ROS headers do
# not compile as C++20; what they call of Vantage sits behind C++17 headers in C++20 libraries.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROS IMPORTED_TARGET GLOBAL
  roscpp tf2_ros tf2_msgs sensor_msgs geometry_msgs nav_msgs visualization_msgs std_srvs std_msgs)
find_program(ROS_PYTHON /usr/bin/python3)
set(gencpp /usr/lib/gencpp/gen_cpp.py)
set(genpy_dir /usr/lib/genpy)
if(NOT ROS_FOUND OR NOT EXISTS ${gencpp} OR NOT EXISTS ${genpy_dir}/genmsg_py.py)
  message(STATUS "ROS 1 packages not found: the ROS bridge is not built (scripts/setup installs them)")
  return()
endif()
message(STATUS "ROS 1 found: building vantage_ros_bridge and vantage_sim_robot")

# vantage_msgs: C++ headers (gencpp) and a Python package (genpy), straight from the generators.
set(msg_names ModelStats ScoredView ViewStats)
set(srv_names EvaluateViews PlanViews SaveModel)
set(cpp_out ${CMAKE_CURRENT_BINARY_DIR}/msg_gen)
# The package folder roslaunch and rostest find through ROS_PACKAGE_PATH=<build>/ros.
set(VANTAGE_ROS_PACKAGE_DIR ${CMAKE_BINARY_DIR}/ros/vantage_ros CACHE INTERNAL "")
set(VANTAGE_ROS_PYTHON_DIR ${CMAKE_BINARY_DIR}/ros/python CACHE INTERNAL "")
set(py_out ${VANTAGE_ROS_PYTHON_DIR}/vantage_msgs)
set(include_flags
  -Ivantage_msgs:${CMAKE_CURRENT_SOURCE_DIR}/msg
  -Istd_msgs:/usr/share/std_msgs/msg
  -Igeometry_msgs:/usr/share/geometry_msgs/msg
  -Inav_msgs:/usr/share/nav_msgs/msg)
set(generated_headers)
set(generated_python ${py_out}/__init__.py ${py_out}/msg/__init__.py ${py_out}/srv/__init__.py)
set(sources)
foreach(name IN LISTS msg_names)
  list(APPEND sources ${CMAKE_CURRENT_SOURCE_DIR}/msg/${name}.msg)
  list(APPEND generated_headers ${cpp_out}/vantage_msgs/${name}.h)
  list(APPEND generated_python ${py_out}/msg/_${name}.py)
endforeach()
foreach(name IN LISTS srv_names)
  list(APPEND sources ${CMAKE_CURRENT_SOURCE_DIR}/srv/${name}.srv)
  list(APPEND generated_headers ${cpp_out}/vantage_msgs/${name}.h
       ${cpp_out}/vantage_msgs/${name}Request.h ${cpp_out}/vantage_msgs/${name}Response.h)
  list(APPEND generated_python ${py_out}/srv/_${name}.py)
endforeach()
set(commands)
foreach(name IN LISTS msg_names)
  set(file ${CMAKE_CURRENT_SOURCE_DIR}/msg/${name}.msg)
  list(APPEND commands
    COMMAND ${ROS_PYTHON} ${gencpp} ${file} -p vantage_msgs -o ${cpp_out}/vantage_msgs
            -e /usr/share/gencpp ${include_flags}
    COMMAND ${ROS_PYTHON} ${genpy_dir}/genmsg_py.py ${file} -p vantage_msgs -o ${py_out}/msg
            ${include_flags})
endforeach()
foreach(name IN LISTS srv_names)
  set(file ${CMAKE_CURRENT_SOURCE_DIR}/srv/${name}.srv)
  list(APPEND commands
    COMMAND ${ROS_PYTHON} ${gencpp} ${file} -p vantage_msgs -o ${cpp_out}/vantage_msgs
            -e /usr/share/gencpp ${include_flags}
    COMMAND ${ROS_PYTHON} ${genpy_dir}/gensrv_py.py ${file} -p vantage_msgs -o ${py_out}/srv
            ${include_flags})
endforeach()
add_custom_command(
  OUTPUT ${generated_headers} ${generated_python}
  ${commands}
  COMMAND ${ROS_PYTHON} ${genpy_dir}/genmsg_py.py --initpy -p vantage_msgs -o ${py_out}/msg
  COMMAND ${ROS_PYTHON} ${genpy_dir}/gensrv_py.py --initpy -p vantage_msgs -o ${py_out}/srv
  COMMAND ${CMAKE_COMMAND} -E touch ${py_out}/__init__.py
  DEPENDS ${sources}
  COMMENT "Generating vantage_msgs (C++ and Python) with gencpp and genpy")
add_custom_target(vantage_msgs ALL DEPENDS ${generated_headers} ${generated_python})

# C++20 behind C++17 headers: the gRPC client (wire library) and the simulated camera.
add_library(vantage_ros_client src/vantage_client.cc)
target_include_directories(vantage_ros_client PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vantage_ros_client PUBLIC vantage::proto gRPC::grpc++ PRIVATE vantage::wire)
vantage_target_options(vantage_ros_client)

add_library(vantage_ros_camera src/simulated_camera.cc)
target_include_directories(vantage_ros_camera PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vantage_ros_camera PUBLIC Eigen3::Eigen PRIVATE vantage_sim_client vantage::sim)
vantage_target_options(vantage_ros_camera)

# A cloud's bytes into a scan request (the core's sensor rays, the wire library's floats).
add_library(vantage_ros_cloud src/cloud_conversion.cc)
target_include_directories(vantage_ros_cloud PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(vantage_ros_cloud PUBLIC vantage::proto PRIVATE vantage::wire vantage::core)
vantage_target_options(vantage_ros_cloud)

# C++17 from here on. The bridge's parts besides the node: its parameters and its markers
# (ros_conversions.h is header-only); tests/ros links them too.
add_library(vantage_ros_bridge_parts src/ros_params.cc src/markers.cc)
add_dependencies(vantage_ros_bridge_parts vantage_msgs)
target_include_directories(vantage_ros_bridge_parts SYSTEM PUBLIC ${cpp_out})
target_link_libraries(vantage_ros_bridge_parts PUBLIC PkgConfig::ROS vantage_ros_client
                                                      vantage_ros_cloud)
set_target_properties(vantage_ros_bridge_parts PROPERTIES CXX_STANDARD 17)
vantage_target_options(vantage_ros_bridge_parts)

foreach(node IN ITEMS vantage_ros_bridge vantage_sim_robot)
  if(node STREQUAL vantage_ros_bridge)
    add_executable(${node} src/bridge_node.cc)
    target_link_libraries(${node} PRIVATE vantage_ros_bridge_parts)
  else()
    add_executable(${node} src/sim_robot_node.cc)
    target_link_libraries(${node} PRIVATE vantage_ros_camera)
  endif()
  add_dependencies(${node} vantage_msgs)
  target_include_directories(${node} SYSTEM PRIVATE ${cpp_out})
  target_link_libraries(${node} PRIVATE PkgConfig::ROS)
  set_target_properties(${node} PROPERTIES CXX_STANDARD 17
                                           RUNTIME_OUTPUT_DIRECTORY ${VANTAGE_ROS_PACKAGE_DIR})
  vantage_target_options(${node})
endforeach()

# The package folder: package.xml, the launch files, the RViz config, the nodes and the server.
foreach(file IN ITEMS package.xml launch/bridge.launch launch/loop.launch rviz/vantage.rviz)
  configure_file(${file} ${VANTAGE_ROS_PACKAGE_DIR}/${file} COPYONLY)
endforeach()
if(TARGET vantage-server)
  file(GENERATE OUTPUT ${VANTAGE_ROS_PACKAGE_DIR}/vantage-server
       INPUT ${CMAKE_CURRENT_SOURCE_DIR}/vantage-server-node.in
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ
                        WORLD_EXECUTE)
endif()
