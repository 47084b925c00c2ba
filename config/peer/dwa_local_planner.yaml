# dwa_local_planner for the thesis robot (differential drive): the speeds and accelerations of our Avoidance
# nodelet (config/avoidance.yaml), move_base's goal tolerances.
DWAPlannerROS:
  odom_topic: /odom           # made from tf by scripts/odom_from_tf.py
  holonomic_robot: false
  max_vel_trans: 0.4          # m/s
  min_vel_trans: 0.05
  max_vel_x: 0.4
  min_vel_x: -0.1             # a little backwards to get free
  max_vel_y: 0.0
  min_vel_y: 0.0
  max_vel_theta: 1.2          # rad/s
  min_vel_theta: 0.3
  acc_lim_x: 1.0              # m/s^2
  acc_lim_y: 0.0
  acc_lim_theta: 3.0          # rad/s^2
  acc_lim_trans: 1.0
  xy_goal_tolerance: 0.1      # m
  yaw_goal_tolerance: 0.1     # rad
  latch_xy_goal_tolerance: true
  sim_time: 1.5               # s of each trajectory scored
  sim_granularity: 0.025      # m
  vx_samples: 10
  vy_samples: 1
  vth_samples: 20
  path_distance_bias: 32.0
  goal_distance_bias: 20.0
  occdist_scale: 0.02
  forward_point_distance: 0.325
  stop_time_buffer: 0.2
  scaling_speed: 0.25
  max_scaling_factor: 0.2
  oscillation_reset_dist: 0.05
  prune_plan: true
  publish_traj_pc: false
  publish_cost_grid_pc: false
