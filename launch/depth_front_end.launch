<launch>
  <!-- Depth front end: the head's tf chain and depth image -> obstacle points, in one nodelet manager.
       Give `manager` to load into an existing manager instead of starting one. -->
  <arg name="manager" default="dpn_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="fixed_frame" default="odom" doc="REP-105 frame of the obstacle memory, polygons, grids and control"/>
  <arg name="depth_topic" default="/camera/depth/image_raw"/>
  <arg name="camera_info_topic" default="/camera/depth/camera_info"/>
  <!-- raw, or compressedDepth (then depth_topic/compressedDepth is read: sensor_msgs/CompressedImage) -->
  <arg name="depth_transport" default="raw"/>
  <arg name="config" default="$(find depth_polygon_nav)/config/depth_front_end.yaml"/>
  <!-- Who publishes the head's tf: HeadTf (head_tf), the URDF through robot_state_publisher (description, which
       then wins: HeadTf stays off, so no frame has two parents), or neither (head_tf:=false: the robot's own
       driver or URDF does). -->
  <arg name="head_tf" default="true" doc="start the HeadTf nodelet (unless description is true)"/>
  <arg name="description" default="false" doc="urdf/thesis_robot.urdf + robot_state_publisher (description.launch)"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <rosparam command="load" file="$(arg config)"/>
  <node if="$(eval head_tf and not description)" pkg="nodelet" type="nodelet" name="head_tf"
        args="load depth_polygon_nav/HeadTf $(arg manager)" output="screen"/>
  <include if="$(arg description)" file="$(find depth_polygon_nav)/launch/description.launch"/>
  <node pkg="nodelet" type="nodelet" name="depth_to_points" args="load depth_polygon_nav/DepthToPoints $(arg manager)"
        output="screen">
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <param name="image_transport" value="$(arg depth_transport)"/>
    <remap from="depth/image_raw" to="$(arg depth_topic)"/>
    <remap from="depth/camera_info" to="$(arg camera_info_topic)"/>
  </node>
</launch>
