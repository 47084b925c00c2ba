<launch>
  <!-- Drive the live simulator: the scene simulator on simulated time, the whole pipeline and the avoidance
       loop with its move_base action server. Send goals with rviz's 2D Nav Goal or the action:
         roslaunch depth_polygon_nav sim_drive.launch rviz:=true -->
  <arg name="scene" default="$(find depth_polygon_nav)/config/scenes/thesis_room.yaml"/>
  <arg name="fusion" default="false" doc="also the grid fusion and its virtual scan (the blocking check uses it)"/>
  <arg name="rviz" default="false"/>
  <include file="$(find depth_polygon_nav)/launch/simulator.launch">
    <arg name="scene" value="$(arg scene)"/>
  </include>
  <include file="$(find depth_polygon_nav)/launch/pipeline.launch">
    <arg name="fusion" value="$(arg fusion)"/>
    <arg name="avoidance" value="true"/>
  </include>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find depth_polygon_nav)/rviz/depth_polygon_nav.rviz -f map"/>
</launch>
