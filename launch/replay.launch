<launch>
  <!-- Replays a recorded (or `dpn simulate`d) bag through the pipeline on simulated time, with rviz.
       roslaunch depth_polygon_nav replay.launch bag:=/abs/path/run.bag [rviz:=false] [rate:=1.0] -->
  <arg name="bag"/>
  <arg name="rviz" default="true"/>
  <arg name="rate" default="1.0"/>
  <arg name="delay" default="2.0" doc="seconds for the nodelets to subscribe before playback starts"/>
  <arg name="mode" default="FRA"/>
  <arg name="planner" default="true"/>
  <arg name="avoidance" default="false"/>
  <arg name="fixed_frame" default="odom"/>
  <arg name="head_tf" default="true"
       doc="false when the bag already carries the head's tf (recorded with robot_state_publisher or HeadTf)"/>
  <arg name="depth_transport" default="raw" doc="raw, or compressedDepth when the bag carries that"/>

  <param name="use_sim_time" value="true"/>
  <include file="$(find depth_polygon_nav)/launch/pipeline.launch">
    <arg name="mode" value="$(arg mode)"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="avoidance" value="$(arg avoidance)"/>
    <arg name="fixed_frame" value="$(arg fixed_frame)"/>
    <arg name="depth_transport" value="$(arg depth_transport)"/>
    <arg name="head_tf" value="$(arg head_tf)"/>
  </include>
  <node pkg="rosbag" type="play" name="player" output="screen"
        args="--clock --delay=$(arg delay) --rate=$(arg rate) $(arg bag)"/>
  <!-- rviz's robot model: HeadTf broadcasts the URDF's frames, so the description alone draws the robot. -->
  <param if="$(arg rviz)" name="robot_description" textfile="$(find depth_polygon_nav)/urdf/thesis_robot.urdf"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find depth_polygon_nav)/rviz/depth_polygon_nav.rviz -f $(arg fixed_frame)"/>
</launch>
