<launch>
  <!-- The Planner nodelet. Give `manager` to load it into a running nodelet manager (the pipeline's). -->
  <arg name="manager" default="planner_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="goal_topic" default="/move_base_simple/goal"
       doc="goals to plan to (PoseStamped, e.g. rviz's 2D Nav Goal); the Planner gives each an id"/>
  <arg name="action_goal_topic" default="action_goal"
       doc="goals with their ids (move_base_msgs/MoveBaseActionGoal); the pipeline with avoidance gives /move_base/accepted_goal"/>
  <arg name="clear_goal_topic" default="clear_goal"
       doc="the id of a goal that ended (actionlib_msgs/GoalID): the Planner stops replanning it; the pipeline with avoidance gives /move_base/goal_ended"/>
  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>
  <node pkg="nodelet" type="nodelet" name="planner" args="load depth_polygon_nav/Planner $(arg manager)" output="screen">
    <rosparam command="load" file="$(find depth_polygon_nav)/config/planner.yaml"/>
    <remap from="goal" to="$(arg goal_topic)"/>
    <remap from="action_goal" to="$(arg action_goal_topic)"/>
    <remap from="clear_goal" to="$(arg clear_goal_topic)"/>
  </node>
</launch>
