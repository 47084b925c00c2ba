<launch>
  <!-- The thesis robot's description (urdf/thesis_robot.urdf) on /robot_description, and robot_state_publisher
       turning /joint_states (ptu_pan, ptu_tilt) into its tf: the whole chain base_footprint -> ... ->
       camera_depth_optical_frame, the same frames and values the HeadTf nodelet broadcasts. Run one or the
       other, never both (depth_front_end.launch / pipeline.launch: description:=true leaves HeadTf out). -->
  <arg name="model" default="$(find depth_polygon_nav)/urdf/thesis_robot.urdf"/>
  <param name="robot_description" textfile="$(arg model)"/>
  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher" output="screen"/>
</launch>
