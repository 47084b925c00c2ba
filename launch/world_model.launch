<!-- The world model (FRA/AWR point store) and the polygonizer in one nodelet manager.
     in:  obstacle_points + view_footprint (from DepthToPoints), scan (its beams' free space is forgotten, FRA),
          tf fixed_frame (odom) -> base_footprint and -> the laser frame
     out: world_points, polygons, polygon_markers -->
<launch>
  <arg name="manager" default="dpn_manager"/>
  <arg name="start_manager" default="true" doc="false: load into an already running manager"/>
  <arg name="fixed_frame" default="odom" doc="REP-105 frame of the obstacle memory, polygons, grids and control"/>
  <arg name="mode" default="FRA" doc="FRA or AWR"/>
  <arg name="scan_topic" default="/scan" doc="laser scan whose free space clears the world model"/>
  <arg name="clear_with_scan" default="false" doc="true: the laser's beams forget stored points (passes under tables)"/>
  <arg name="config" default="$(find depth_polygon_nav)/config/world_model.yaml"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
        output="screen"/>

  <rosparam command="load" file="$(arg config)"/>
  <node pkg="nodelet" type="nodelet" name="world_model" output="screen"
        args="load depth_polygon_nav/WorldModel $(arg manager)">
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="clear_with_scan" value="$(arg clear_with_scan)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="polygonizer" output="screen"
        args="load depth_polygon_nav/Polygonizer $(arg manager)"/>
</launch>
