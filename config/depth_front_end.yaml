# DepthToPoints: depth image -> obstacle points (thesis 3.1.1-3.1.3).
depth_to_points:
  # fixed_frame: the launch files\' fixed_frame arg (default odom, REP-105)
  min_range: 0.5      # m, the Kinect measures nothing nearer
  max_range: 3.5      # m, beyond this its depth is too coarse to keep (thesis 3.1.3)
  h_min: 0.05         # m, lower edge of the robot's height band (floor below)
  h_max: 1.5          # m, upper edge (the robot with its sensor head)
  footprint_columns: 64
  footprint_margin: 0.05
  tf_timeout: 0.1     # s to wait for the camera pose at the image stamp
# HeadTf: the thesis robot's sensor head (ch. 5.3).
head_tf:
  base_height: 0.24
  ptu_offset: [0.156, 0.0, 1.1]
  camera_offset: [0.0, 0.011, 0.117]
  epsilon: 0.0383972       # 2.2 deg mounting roll correction
  tilt_offset: 0.1396263   # 8 deg: commanded 45, real 53
