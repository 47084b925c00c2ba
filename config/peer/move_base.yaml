# move_base for the thesis robot: navfn on the global costmap, dwa_local_planner on the local one.
base_global_planner: navfn/NavfnROS
base_local_planner: dwa_local_planner/DWAPlannerROS
controller_frequency: 10.0    # Hz of cmd_vel, as our Avoidance nodelet's rate
planner_frequency: 1.0        # Hz: replan while driving, things move
planner_patience: 5.0         # s
controller_patience: 10.0     # s
oscillation_timeout: 10.0     # s
oscillation_distance: 0.2     # m
conservative_reset_dist: 3.0  # m
recovery_behavior_enabled: true
clearing_rotation_allowed: true
shutdown_costmaps: false
max_planning_retries: -1
NavfnROS:
  allow_unknown: true         # plan through what no sensor has seen yet
  default_tolerance: 0.0
  visualize_potential: false
