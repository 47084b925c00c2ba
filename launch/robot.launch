<launch>
  <!-- On the robot: the Kinect through libfreenect (kinect.launch), the robot description (URDF, published by
       robot_state_publisher from /joint_states) and the whole pipeline. The localization (map -> odom) and the
       base driver (odom -> base_footprint, /scan, /odom) run alongside, as on any ROS robot.
       roslaunch depth_polygon_nav robot.launch [avoidance:=true] [kinect:=false when another driver runs] -->
  <arg name="fixed_frame" default="odom"/>
  <arg name="kinect" default="true" doc="start the libfreenect driver; false when another driver publishes /camera/depth"/>
  <arg name="device_index" default="0"/>
  <arg name="camera_info_url" default=""/>
  <arg name="depth_transport" default="raw"/>
  <arg name="planner" default="true"/>
  <arg name="avoidance" default="false"/>
  <arg name="fusion" default="true"/>

  <include if="$(arg kinect)" file="$(find depth_polygon_nav)/launch/kinect.launch">
    <arg name="device_index" value="$(arg device_index)"/>
    <arg name="camera_info_url" value="$(arg camera_info_url)"/>
  </include>
  <include file="$(find depth_polygon_nav)/launch/pipeline.launch">
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="description" value="true"/>
    <arg name="depth_transport" value="$(arg depth_transport)"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="avoidance" value="$(arg avoidance)"/>
    <arg name="fusion" value="$(arg fusion)"/>
  </include>
</launch>
