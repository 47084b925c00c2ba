# GridFusion: Kinect grid + laser grid -> fused grid -> virtual scan (thesis 5.2, tables 5.3/5.4).
# Live (dynamic_reconfigure, cfg/GridFusion.cfg): grid_period, laser_max_range, unknown_is_obstacle, the hit/miss
# probabilities as kinect_p_hit etc., the virtual scan's range_max as virtual_scan_range_max (0: the laser's);
# a changed sensor model starts the grids afresh. Size and resolution are load-time only. A bad value here
# is refused: /diagnostics says ERROR naming it and nothing is fused.
grid_fusion:
  # fixed_frame: the launch files\' fixed_frame arg (default odom, REP-105)
  tf_timeout: 0.1          # s after a scan's stamp to wait for the laser pose; then the scan is dropped
  queue_size: 10           # scans waiting for their pose at most (and the subscriber queues)
  expected_rate: 0.0       # Hz of scans for /diagnostics (0: reported, not judged)
  grid_period: 0.2         # s between grid messages (the virtual scan follows every scan)
  size_x: 10.0             # m, rolling window around the robot
  size_y: 10.0
  resolution: 0.05         # m per cell
  recentre_distance: 1.0   # m the robot may stray from the window centre before the window moves
  laser_max_range: 0.0     # m; beyond it laser readings only clear (0: the scan's range_max)
  unknown_is_obstacle: false  # virtual scan: whether never-observed cells stop a beam
  kinect:                  # sensor model of the Kinect grid (probabilities)
    p_hit: 0.7
    p_miss: 0.4
    p_min: 0.12
    p_max: 0.97
    p_occupied: 0.6
    p_free: 0.45
  laser:
    p_hit: 0.7
    p_miss: 0.4
    p_min: 0.12
    p_max: 0.97
    p_occupied: 0.6
    p_free: 0.45
  # virtual_scan: angle_min/angle_max/angle_increment (rad), range_min/range_max (m); unset: the laser's.
