<launch>
  <!-- The whole pipeline in one nodelet manager: head tf, depth -> points, world model, polygonizer, planner.
       On the robot: roslaunch depth_polygon_nav pipeline.launch (the Kinect driver and localization run
       alongside). For recorded data use replay.launch. -->
  <arg name="manager" default="dpn_manager"/>
  <arg name="fixed_frame" default="odom"
       doc="REP-105 frame of the obstacle memory, polygons, grids and control; goals may come in any frame tf knows"/>
  <arg name="mode" default="FRA" doc="world model: FRA (forget what is seen anew) or AWR (add only)"/>
  <arg name="depth_topic" default="/camera/depth/image_raw"/>
  <arg name="camera_info_topic" default="/camera/depth/camera_info"/>
  <arg name="depth_transport" default="raw" doc="raw, or compressedDepth (reads depth_topic/compressedDepth)"/>
  <arg name="planner" default="true"/>
  <arg name="avoidance" default="false" doc="drive the plan: Avoidance nodelet on cmd_vel (thesis 4.4.5)"/>
  <arg name="fusion" default="true" doc="grid fusion of Kinect and laser, virtual scan (thesis 5.2)"/>
  <arg name="diagnostics" default="true" doc="aggregate the nodelets' /diagnostics by stage on /diagnostics_agg"/>
  <arg name="head_tf" default="true" doc="HeadTf nodelet for the head's tf (false: the robot publishes it)"/>
  <arg name="description" default="false" doc="URDF + robot_state_publisher for the head's tf instead of HeadTf"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <param name="num_worker_threads" value="4"/>
  </node>
  <include file="$(find depth_polygon_nav)/launch/depth_front_end.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="depth_topic" value="$(arg depth_topic)"/>
    <arg name="camera_info_topic" value="$(arg camera_info_topic)"/>
    <arg name="depth_transport" value="$(arg depth_transport)"/>
    <arg name="head_tf" value="$(arg head_tf)"/>
    <arg name="description" value="$(arg description)"/>
  </include>
  <include if="$(arg fusion)" file="$(find depth_polygon_nav)/launch/grid_fusion.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
  </include>
  <include file="$(find depth_polygon_nav)/launch/world_model.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="mode" value="$(arg mode)"/>
  </include>
  <include if="$(arg planner)" file="$(find depth_polygon_nav)/launch/planner.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
    <!-- With avoidance, goals come through its move_base action, which hands them on with their ids (and the
         Planner's plain goal topic stays its own, unused). -->
    <arg name="goal_topic" value="$(eval 'goal' if arg('avoidance') else '/move_base_simple/goal')"/>
    <arg name="action_goal_topic" value="$(eval '/move_base/accepted_goal' if arg('avoidance') else 'action_goal')"/>
    <arg name="clear_goal_topic" value="$(eval '/move_base/goal_ended' if arg('avoidance') else 'clear_goal')"/>
  </include>
  <include if="$(arg avoidance)" file="$(find depth_polygon_nav)/launch/avoidance.launch">
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
  </include>
  <node if="$(arg diagnostics)" pkg="diagnostic_aggregator" type="aggregator_node" name="diagnostic_aggregator">
    <rosparam command="load" file="$(find depth_polygon_nav)/config/diagnostics.yaml"/>
  </node>
</launch>
