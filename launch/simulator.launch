<launch>
  <!-- The live scene simulator on simulated time. The head tf (HeadTf nodelet) is started separately by the
       pipeline's launch files, as on the robot. -->
  <arg name="scene" default="$(find depth_polygon_nav)/config/scenes/thesis_room.yaml"/>
  <arg name="drive" default="differential"/>
  <arg name="start_x" default="0.0"/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_yaw" default="0.0"/>
  <arg name="tilt" default="0.4363"/>  <!-- reported 25 deg down -->
  <arg name="real_time_factor" default="1.0"/>
  <arg name="depth_rate" default="10.0"/>
  <arg name="seed" default="1"/>
  <arg name="odom_scale_error" default="0.0" doc="odometry drift: extra metres per metre driven"/>
  <arg name="odom_yaw_drift" default="0.0" doc="odometry drift: rad per metre driven (map -> odom corrects it)"/>
  <arg name="ground_truth_rate" default="1.0" doc="Hz of ~ground_truth (at most the pose rate, 20 Hz)"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="depth_polygon_nav" type="scene_simulator" name="scene_simulator" output="screen" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="drive" value="$(arg drive)"/>
    <param name="start_x" value="$(arg start_x)"/>
    <param name="start_y" value="$(arg start_y)"/>
    <param name="start_yaw" value="$(arg start_yaw)"/>
    <param name="tilt" value="$(arg tilt)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="depth_rate" value="$(arg depth_rate)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="odom_scale_error" value="$(arg odom_scale_error)"/>
    <param name="odom_yaw_drift" value="$(arg odom_yaw_drift)"/>
    <param name="ground_truth_rate" value="$(arg ground_truth_rate)"/>
  </node>
</launch>
