# move_base's local costmap: a 4 m x 4 m window rolling with the robot, for dwa_local_planner.
local_costmap:
  global_frame: odom
  rolling_window: true
  static_map: false
  width: 4.0
  height: 4.0
  resolution: 0.05
  update_frequency: 5.0       # Hz
  publish_frequency: 2.0      # Hz
