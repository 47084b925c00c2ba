<launch>
  <!-- The running pipeline for scripts/measure_latency.py: the live simulator on the wall clock (stamps are
       receive-comparable), the Kinect at 30 Hz, odometry and head joints at 100 Hz as on a robot, people
       crossing the hall so every frame changes the world. -->
  <arg name="scene" default="$(find depth_polygon_nav)/config/scenes/dynamic.yaml"/>
  <arg name="depth_rate" default="30.0"/>
  <arg name="tf_rate" default="100.0"/>
  <arg name="avoidance" default="false" doc="drive the plan (scripts/measure_stop_latency.py)"/>
  <arg name="store_moving" default="true" doc="store the people crossing in the world model"/>
  <arg name="fusion" default="true" doc="grid fusion and its virtual scan"/>
  <arg name="depth_relay" default="false"
       doc="the simulator's depth frames on /sensor/camera/depth/*, passed on by scripts/measure_stop_latency.py"/>
  <param name="/use_sim_time" value="false"/>
  <node pkg="depth_polygon_nav" type="scene_simulator" name="scene_simulator" output="log" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="drive" value="differential"/>
    <param name="publish_clock" value="false"/>
    <param name="depth_rate" value="$(arg depth_rate)"/>
    <param name="pose_rate" value="$(arg tf_rate)"/>
    <param name="joint_state_rate" value="$(arg tf_rate)"/>
    <param name="scan_rate" value="10.0"/>
    <remap if="$(arg depth_relay)" from="camera/depth/image_raw" to="sensor/camera/depth/image_raw"/>
    <remap if="$(arg depth_relay)" from="camera/depth/camera_info" to="sensor/camera/depth/camera_info"/>
  </node>
  <include file="$(find depth_polygon_nav)/launch/pipeline.launch">
    <arg name="diagnostics" value="false"/>
    <arg name="avoidance" value="$(arg avoidance)"/>
    <arg name="fusion" value="$(arg fusion)"/>
  </include>
  <!-- The people crossing are stored, so the world, the polygons and the plan change with every frame: the
       cost measured is a full update per frame (on a robot they are left to the avoidance loop). -->
  <param name="world_model/ignore_moving" value="$(eval not arg('store_moving'))"/>
</launch>
