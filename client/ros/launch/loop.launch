<!-- The reconstruction loop over ROS: vantage-server, the bridge and the simulated free-flyer
     camera, which prints the coverage after each view and ends the launch when it is done.
     roslaunch vantage_ros loop.launch object:=bunny views:=12 -->
<launch>
  <arg name="port" default="50071"/>
  <arg name="object" default="bunny"/>
  <arg name="size" default="0.4"/>
  <arg name="views" default="12"/>
  <arg name="server_log_level" default="warning"/>
  <arg name="rviz" default="false"/>
  <arg name="linger" default="0"/>
  <node name="vantage_server" pkg="vantage_ros" type="vantage-server"
        args="--listen 127.0.0.1:$(arg port) --log-level $(arg server_log_level)" required="true"/>
  <node name="vantage_ros_bridge" pkg="vantage_ros" type="vantage_ros_bridge" output="screen">
    <param name="server" value="127.0.0.1:$(arg port)"/>
    <!-- Markers after every cloud: the simulated robot reads its coverage off them. -->
    <param name="marker_period" value="0"/>
  </node>
  <node name="vantage_sim_robot" pkg="vantage_ros" type="vantage_sim_robot" output="screen"
        required="true">
    <param name="object" value="$(arg object)"/>
    <param name="size" value="$(arg size)"/>
    <param name="views" value="$(arg views)"/>
    <param name="linger" value="$(arg linger)"/>
  </node>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz"
        args="-d $(find vantage_ros)/rviz/vantage.rviz"/>
</launch>
