<?xml version="1.0"?>
<!-- The package roslaunch and rostest find: the build puts this file, the launch files, the RViz
     config and the nodes in <build>/ros/vantage_ros; put <build>/ros on ROS_PACKAGE_PATH. -->
<package format="2">
  <name>vantage_ros</name>
  <version>0.1.0</version>
  <description>Vantage's ROS 1 bridge to a vantage-server session, and a simulated free-flyer
    camera that reconstructs a mesh through it.</description>
  <maintainer email="vantage@example.org">Vantage</maintainer>
  <license>Apache-2.0</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>tf2_ros</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_srvs</depend>
</package>
