<launch>
  <!-- A Kinect through libfreenect: depth/image_raw (16UC1 mm) + depth/camera_info in camera_depth_optical_frame,
       joint_states (tilt motor), imu (accelerometer), tilt_angle (std_msgs/Float64, rad) under ns.
       Without a device: `fakenect DIR roslaunch depth_polygon_nav kinect.launch` plays a fakenect recording
       (e.g. one written by `dpn simulate -\-fakenect DIR`). -->
  <arg name="ns" default="camera"/>
  <arg name="manager" default="kinect_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="device_index" default="0"/>
  <arg name="camera_info_url" default=""/>
  <arg name="depth_frame_id" default="camera_depth_optical_frame"/>
  <arg name="imu_frame_id" default="camera_link"/>
  <arg name="tilt_joint" default="camera_tilt_joint"/>
  <arg name="depth_mode" default="auto"/>

  <group ns="$(arg ns)">
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
          output="screen"/>
    <node pkg="nodelet" type="nodelet" name="driver" args="load depth_polygon_nav/FreenectDriver $(arg manager)"
          output="screen">
      <param name="device_index" value="$(arg device_index)"/>
      <param name="camera_info_url" value="$(arg camera_info_url)"/>
      <param name="frame_id" value="$(arg depth_frame_id)"/>
      <param name="imu_frame_id" value="$(arg imu_frame_id)"/>
      <param name="tilt_joint" value="$(arg tilt_joint)"/>
      <param name="depth_mode" value="$(arg depth_mode)"/>
    </node>
  </group>
</launch>
