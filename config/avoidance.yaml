# Avoidance nodelet (depth_polygon_nav/Avoidance) defaults; load into the nodelet's private namespace.
# Live (dynamic_reconfigure, cfg/Avoidance.cfg): the speeds, accelerations, lookahead, check_distance, margin,
# clear_time, replan_timeout, wait_time, prediction_time, xy_goal_tolerance, yaw_goal_tolerance; e.g. /usr/lib/dynamic_reconfigure/dynparam set /avoidance max_linear 0.2.
# A bad value here is refused: /diagnostics says ERROR naming it and no cmd_vel is published.
rate: 10.0                  # Hz of cmd_vel
expected_rate: 0.0          # Hz of obstacle_points for /diagnostics (0: reported, not judged)
# fixed_frame: the launch files\' fixed_frame arg (default odom, REP-105)
robot_frame: base_footprint
# Path follower (pure pursuit on the path's arc length)
lookahead: 0.4              # m
max_linear: 0.4             # m/s
max_angular: 1.2            # rad/s
max_linear_accel: 1.0       # m/s^2 (braking too)
max_angular_accel: 3.0      # rad/s^2
xy_goal_tolerance: 0.1      # m from the goal counts as arrived (move_base's name)
yaw_goal_tolerance: 0.1     # rad off the goal's yaw after the turn on the spot at the goal
rotate_in_place_angle: 1.0  # rad: a steering target further off the heading is turned to on the spot
# Blocking check (thesis 4.4.5): obstacle points within robot_radius + margin of the next check_distance of path
robot_radius: 0.25          # m, as the Planner's
margin: 0.05                # m added to robot_radius (less where the planned path has less room, not below robot_radius)
check_distance: 1.2         # m of path ahead of the robot
clear_time: 1.0             # s the old path must stay clear before it is driven on
replan_timeout: 15.0        # s stopped without a plan before the state becomes failed (action: ABORTED, timeout)
wait_time: 2.0              # s after a stop a path around the blocker is held back: someone walking past clears first
prediction_time: 3.0        # s ahead people who walk are predicted (where they will be, not where they are); 0: off
obstacle_timeout: 1.0       # s after which a sensor's points (depth, scan, virtual_scan) no longer block
# Per sensor (default obstacle_timeout): obstacle_points_timeout, scan_timeout, virtual_scan_timeout (s)
# move_base action (server /move_base)
max_plan_failures: 5        # failed plans in a row before a first path: ABORTED (no path / start in collision)
