# move_base's global costmap: no map server, so a fixed window in odom over the scenes (x -4..16 m, y -5..5 m),
# built from the sensors alone as the robot drives.
global_costmap:
  global_frame: odom
  rolling_window: false
  static_map: false
  width: 20.0
  height: 10.0
  origin_x: -4.0
  origin_y: -5.0
  resolution: 0.05
  update_frequency: 2.0       # Hz
  publish_frequency: 0.5      # Hz
