<?xml version="1.0"?>
<!-- The thesis robot (KTH 2011, ch. 5.3): a Pioneer P3-DX with a pan/tilt unit on a mast and a Kinect on it.
     The numbers are RobotGeometry's defaults (perception/robot_geometry.hpp, config/depth_front_end.yaml):
     base_height 0.24, ptu_offset (0.156, 0, 1.1), camera_offset (0, 0.011, 0.117), epsilon 2.2 deg,
     tilt_offset 8 deg. Joint signs as HeadTf's: ptu_pan turns the head counter-clockwise seen from above,
     ptu_tilt > 0 lowers the view; the reported tilt is the joint, the real one 8 deg further down
     (fixed joint ptu_tilt_offset). Sensor frames per rgbd_launch: camera_link -> camera_depth_frame ->
     camera_depth_optical_frame. Plain URDF (no xacro in Debian 12); test/unit/test_urdf_chain.cpp checks it. -->
<robot name="thesis_robot">
  <material name="red"><color rgba="0.7 0.1 0.1 1.0"/></material>
  <material name="grey"><color rgba="0.5 0.5 0.5 1.0"/></material>
  <material name="black"><color rgba="0.1 0.1 0.1 1.0"/></material>

  <link name="base_footprint"/>

  <!-- The P3-DX body: a cylinder of radius 0.25 m from the floor up to base_link, a mast up to the PTU. -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 -0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.25" length="0.24"/></geometry>
      <material name="red"/>
    </visual>
    <visual>
      <origin xyz="0.156 0 0.52" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="1.04"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.24" rpy="0 0 0"/>
  </joint>

  <link name="ptu_base">
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.06"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="ptu_base_joint" type="fixed">
    <parent link="base_link"/>
    <child link="ptu_base"/>
    <origin xyz="0.156 0 1.1" rpy="0 0 0"/>
  </joint>

  <link name="ptu_pan_link"/>
  <joint name="ptu_pan" type="revolute">
    <parent link="ptu_base"/>
    <child link="ptu_pan_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.775" upper="2.775" effort="10" velocity="1.0"/>
  </joint>

  <!-- The tilt as the unit reports it; ptu_link is the head as it really points. -->
  <link name="ptu_tilt_link"/>
  <joint name="ptu_tilt" type="revolute">
    <parent link="ptu_pan_link"/>
    <child link="ptu_tilt_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.82" upper="0.9" effort="10" velocity="1.0"/>
  </joint>

  <link name="ptu_link">
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.06 0.1 0.06"/></geometry>
      <material name="grey"/>
    </visual>
  </link>
  <joint name="ptu_tilt_offset" type="fixed">
    <parent link="ptu_tilt_link"/>
    <child link="ptu_link"/>
    <origin xyz="0 0 0" rpy="0 0.13962634015954636 0"/>
  </joint>

  <!-- The Kinect body, rolled by -epsilon (its mounting correction). -->
  <link name="camera_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.07 0.28 0.04"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="ptu_link"/>
    <child link="camera_link"/>
    <origin xyz="0 0.011 0.117" rpy="-0.038397243543875255 0 0"/>
  </joint>

  <link name="camera_depth_frame"/>
  <joint name="camera_depth_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_depth_frame"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="camera_depth_optical_frame"/>
  <joint name="camera_depth_optical_joint" type="fixed">
    <parent link="camera_depth_frame"/>
    <child link="camera_depth_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
</robot>
