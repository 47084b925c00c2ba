<launch>
  <!-- Records what replay.launch needs into one bag: depth (raw, or compressedDepth when a compressedDepth
       publisher runs on the robot), camera_info, tf, tf_static, joint_states, scan and odom, lz4-compressed.
       roslaunch depth_polygon_nav record.launch bag:=/abs/path/prefix [depth_transport:=compressedDepth]
       The bag is written as <prefix>_<date>.bag; replay it with replay.launch bag:=... -->
  <arg name="bag" doc="output prefix (absolute path); rosbag appends the date and .bag"/>
  <arg name="depth_transport" default="raw" doc="raw or compressedDepth"/>
  <arg name="depth_topic" default="/camera/depth/image_raw"/>
  <arg name="camera_info_topic" default="/camera/depth/camera_info"/>
  <arg name="extra_topics" default="" doc="more topics, space separated"/>

  <arg if="$(eval depth_transport == 'raw')" name="depth" value="$(arg depth_topic)"/>
  <arg unless="$(eval depth_transport == 'raw')" name="depth" value="$(arg depth_topic)/compressedDepth"/>
  <node pkg="rosbag" type="record" name="recorder" output="screen"
        args="--lz4 -o $(arg bag) $(arg depth) $(arg camera_info_topic) /tf /tf_static /joint_states /scan /odom
              $(arg extra_topics)"/>
</launch>
