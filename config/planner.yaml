# Planner nodelet (depth_polygon_nav/Planner) defaults; load into the nodelet's private namespace.
# Live through dynamic_reconfigure (cfg/Planner.cfg; a change replans the current goal): robot_radius,
# padding, safety_radius, time_budget, path_spacing. A bad value at load stops the nodelet with an ERROR on /diagnostics.
planner: depth_polygon_nav/TangentVisibilityPlanner
robot_radius: 0.25       # m, the robot's disc (Pioneer P3-DX)
padding: 0.03            # m planned beyond robot_radius: what following the path and the polygons' outline err by
safety_radius: 0.5       # m, safeguard r' of the tangent planner (thesis 4.4.4); <= robot_radius turns it off
time_budget: 1.0         # s
path_spacing: 0.05       # m between poses of the published nav_msgs/Path
max_path_length: 1000.0  # m; a farther goal is invalid_input (bounds the poses of one plan)
robot_frame: base_footprint
tf_timeout: 0.2          # s a goal may wait for tf before it counts as dropped (it is still retried)
expected_rate: 0.0       # Hz of the polygons, judged on /diagnostics; 0: not judged
show_graph: false        # publish the examined tangent graph in planner_markers
tangent_visibility_planner:
  safeguard: true
grid_a_star_planner:
  resolution: 0.05       # m
  margin: 1.0            # m around the problem
ompl_planner:
  planner: RRTstar       # RRTstar, PRMstar, BITstar, InformedRRTstar, RRTConnect
  simplify: true
