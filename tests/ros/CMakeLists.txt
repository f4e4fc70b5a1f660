# The ROS bridge with a real ROS master and vantage-server (tests/ros/test_bridge.py), with
# Debian's Python, which has rospy, rosbag and tf2_ros.
find_program(VANTAGE_ROS_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME ros_bridge
  COMMAND ${VANTAGE_ROS_PYTHON} -m unittest -v test_bridge
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(ros_bridge PROPERTIES
  TIMEOUT 400
  ENVIRONMENT
    "PYTHONPATH=${VANTAGE_ROS_PYTHON_DIR}:${VANTAGE_PYTHON_DIR}:${PROJECT_SOURCE_DIR}/tests/python;VANTAGE_BUILD_DIR=${CMAKE_BINARY_DIR};VANTAGE_SERVER=$<TARGET_FILE:vantage-server>;VANTAGE_SIM=$<TARGET_FILE:vantage-sim>;ROS_PACKAGE_PATH=${CMAKE_BINARY_DIR}/ros:/usr/share;PYTHONDONTWRITEBYTECODE=1")

# RViz headless (Xvfb): a screenshot of the loop's markers, kept as build/ros/rviz.png.
find_program(VANTAGE_XVFB_RUN xvfb-run)
find_program(VANTAGE_RVIZ rviz)
if(VANTAGE_XVFB_RUN AND VANTAGE_RVIZ)
  add_test(NAME ros_rviz_screenshot
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rviz_screenshot.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_BINARY_DIR}/ros/rviz.png)
  set_tests_properties(ros_rviz_screenshot PROPERTIES TIMEOUT 400)
endif()

# The bridge's conversions and markers without a ROS master (C++17, like the bridge).
add_executable(vantage_ros_unit_tests cloud_conversion_test.cc)
target_link_libraries(vantage_ros_unit_tests PRIVATE vantage_ros_bridge_parts GTest::gtest
                                                     GTest::gtest_main)
set_target_properties(vantage_ros_unit_tests PROPERTIES CXX_STANDARD 17)
vantage_target_options(vantage_ros_unit_tests)
gtest_discover_tests(vantage_ros_unit_tests TEST_PREFIX ros_ DISCOVERY_TIMEOUT 60)
