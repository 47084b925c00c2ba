<launch>
  <!-- The Avoidance nodelet: follows the Planner's plan_segments, checks them against obstacle_points and
       publishes cmd_vel. Give `manager` to load it into a running nodelet manager (the pipeline's). -->
  <arg name="manager" default="avoidance_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="fixed_frame" default="odom" doc="REP-105 frame of the obstacle memory, polygons, grids and control"/>
  <arg name="cmd_vel_topic" default="/cmd_vel"/>
  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="avoidance" args="load depth_polygon_nav/Avoidance $(arg manager)"
        output="screen">
    <rosparam command="load" file="$(find depth_polygon_nav)/config/avoidance.yaml"/>
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
  </node>
</launch>
