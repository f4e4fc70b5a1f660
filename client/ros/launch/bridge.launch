<!-- The bridge beside a robot stack: roslaunch vantage_ros bridge.launch server:=HOST:PORT
     cloud:=/camera/depth/points world_frame:=map (the session's parameters are the bridge's
     private ones; see the README's "With ROS"). navigation:=true robot_frame:=base_link: a
     navigation map, and the path from the robot's body to the best view on ~best_path. -->
<launch>
  <arg name="server" default="127.0.0.1:50051"/>
  <arg name="cloud" default="cloud"/>
  <arg name="world_frame" default="world"/>
  <arg name="auto_plan" default="false"/>
  <arg name="navigation" default="false"/>
  <arg name="robot_frame" default=""/>
  <arg name="rviz" default="false"/>
  <node name="vantage_ros_bridge" pkg="vantage_ros" type="vantage_ros_bridge" output="screen">
    <param name="server" value="$(arg server)"/>
    <param name="cloud_topic" value="$(arg cloud)"/>
    <param name="world_frame" value="$(arg world_frame)"/>
    <param name="auto_plan" value="$(arg auto_plan)"/>
    <param name="navigation" value="$(arg navigation)"/>
    <param name="robot_frame" value="$(arg robot_frame)"/>
  </node>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz"
        args="-d $(find vantage_ros)/rviz/vantage.rviz"/>
</launch>
