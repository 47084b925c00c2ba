<launch>
  <!-- The ROS navigation stack's move_base on the simulated thesis robot, configured as a ROS user would for it
       (config/peer/): costmap_2d with a VoxelLayer fed by the depth camera and the laser, navfn, dwa_local_planner.
       For `make bench-peer`, beside launch/simulator.launch. move_base is not in Debian: build
       ros-planning/navigation (noetic-devel) into a catkin workspace and source it with `setup.bash extend`.
       The head's tf comes from the URDF (robot_state_publisher); odometry from tf (scripts/odom_from_tf.py). -->
  <arg name="depth_topic" default="/camera/depth/image_raw"/>
  <arg name="decimation" default="4" doc="one depth pixel in this many per axis goes on to the point cloud (nearest, no averaging)"/>
  <arg name="config" default="$(find depth_polygon_nav)/config/peer"/>

  <include file="$(find depth_polygon_nav)/launch/description.launch"/>
  <node pkg="depth_polygon_nav" type="odom_from_tf.py" name="odom_from_tf"/>

  <!-- depth image -> 4x decimated image -> point cloud, in one nodelet manager -->
  <node pkg="nodelet" type="nodelet" name="peer_depth_manager" args="manager"/>
  <node pkg="nodelet" type="nodelet" name="depth_decimate" args="load image_proc/crop_decimate peer_depth_manager">
    <param name="decimation_x" value="$(arg decimation)"/>
    <param name="decimation_y" value="$(arg decimation)"/>
    <param name="interpolation" value="0"/>  <!-- nearest: depth must not be blended across edges -->
    <remap from="camera/image_raw" to="$(arg depth_topic)"/>
    <remap from="camera_out/image_raw" to="/camera/depth_decimated/image_raw"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="depth_points" args="load depth_image_proc/point_cloud_xyz peer_depth_manager">
    <remap from="image_rect" to="/camera/depth_decimated/image_raw"/>
    <remap from="points" to="/camera/depth_decimated/points"/>
  </node>

  <node pkg="move_base" type="move_base" name="move_base" output="screen">
    <rosparam command="load" file="$(arg config)/move_base.yaml"/>
    <rosparam command="load" file="$(arg config)/costmap_common.yaml" ns="global_costmap"/>
    <rosparam command="load" file="$(arg config)/costmap_common.yaml" ns="local_costmap"/>
    <rosparam command="load" file="$(arg config)/global_costmap.yaml"/>
    <rosparam command="load" file="$(arg config)/local_costmap.yaml"/>
    <rosparam command="load" file="$(arg config)/dwa_local_planner.yaml"/>
  </node>
</launch>
