<launch>
  <!-- The Avoidance nodelet: the move_base action server (/move_base; /move_base_simple/goal goes through it),
       hands the goal with its id to the Planner on /move_base/accepted_goal (and its id on /move_base/goal_ended
       when it ends; /move_base/current_goal shows it in rviz), follows the Planner's plan_segments, checks them
       against obstacle_points, the laser scan and the world model's stored points (world_points; the virtual
       scan with ~check_virtual_scan), and publishes cmd_vel only while driving.
       Give `manager` to load it into a running nodelet manager (the pipeline's). -->
  <arg name="manager" default="avoidance_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="fixed_frame" default="odom" doc="REP-105 frame of the obstacle memory, polygons, grids and control"/>
  <arg name="cmd_vel_topic" default="/cmd_vel"/>
  <arg name="scan_topic" default="/scan"/>
  <arg name="virtual_scan_topic" default="/virtual_scan"/>
  <arg name="world_points_topic" default="/world_points" doc="the world model's stored points (checked near the robot)"/>
  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="avoidance" args="load depth_polygon_nav/Avoidance $(arg manager)"
        output="screen">
    <rosparam command="load" file="$(find depth_polygon_nav)/config/avoidance.yaml"/>
    <param name="fixed_frame" value="$(arg fixed_frame)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <remap from="scan" to="$(arg scan_topic)"/>
    <remap from="virtual_scan" to="$(arg virtual_scan_topic)"/>
    <remap from="world_points" to="$(arg world_points_topic)"/>
  </node>
</launch>
