<launch>
  <!-- Grid fusion: the Kinect's obstacle points (DepthToPoints) and the laser scan fused into one grid and a
       virtual scan. Give `manager` to load into an existing manager (e.g. the depth front end's). -->
  <arg name="manager" default="dpn_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="fixed_frame" default="odom" doc="REP-105 frame of the obstacle memory, polygons, grids and control"/>
  <arg name="scan_topic" default="/scan"/>
  <arg name="virtual_scan_topic" default="/virtual_scan"/>
  <arg name="config" default="$(find depth_polygon_nav)/config/grid_fusion.yaml"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <rosparam command="load" file="$(arg config)"/>
  <node pkg="nodelet" type="nodelet" name="grid_fusion" args="load depth_polygon_nav/GridFusion $(arg manager)"
        output="screen">
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
    <remap from="virtual_scan" to="$(arg virtual_scan_topic)"/>
  </node>
</launch>
