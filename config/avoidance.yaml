# Avoidance nodelet (depth_polygon_nav/Avoidance) defaults; load into the nodelet's private namespace.
# Live (dynamic_reconfigure, cfg/Avoidance.cfg): the speeds, accelerations, lookahead, corner_cut, check_distance, margin,
# clear_time, replan_timeout, wait_time, prediction_time, xy_goal_tolerance, yaw_goal_tolerance; e.g. /usr/lib/dynamic_reconfigure/dynparam set /avoidance max_linear 0.2.
# A bad value here is refused: /diagnostics says ERROR naming it and no cmd_vel is published.
rate: 10.0                  # Hz of cmd_vel
expected_rate: 0.0          # Hz of obstacle_points for /diagnostics (0: reported, not judged)
# fixed_frame: the launch files\' fixed_frame arg (default odom, REP-105)
robot_frame: base_footprint
# Path follower (pure pursuit on the path's arc length)
lookahead: 0.4              # m, at most: nearer where the path bends more than corner_cut within it
corner_cut: 0.02            # m the path may bend away from the line to the steering target (no cutting round corners)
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
point_scatter: 0.02         # m points scatter beyond the planner's polygons: a narrow gap is checked this much inside
clear_time: 1.0             # s the old path must stay clear before it is driven on
replan_timeout: 15.0        # s stopped without a plan before the state becomes failed (action: ABORTED, timeout)
wait_time: 2.0              # s after a stop a path around the blocker is held back: someone walking past clears first
prediction_time: 3.0        # s ahead people who walk are predicted (where they will be, not where they are); 0: off
# People who walk (prediction_time > 0): braking, one more step or driving on through their way is weighed.
# Live as well: drive_on_factor, clearance_growth, crossing_memory (and point_scatter above).
drive_on_factor: 2.0        # x prediction_time s the drive-on plan drives before braking: across their way and beyond
min_step_time: 0.1          # s: a shorter control step still counts this long when checking one more step ahead
escape_gain: 0.05           # m one plan must come less close than the other to step into or stop in someone's lane
imminent_time: 1.5          # s: a standing robot escapes into someone's way only if they would reach it this soon
approach_time: 1.0          # s of driving (then braking) that must stay clear while a stopped robot draws nearer
clearance_growth: 0.1       # m of clearance added per second ahead: walkers change speed and heading
wall_turn_distance: 0.75    # m before an obstacle in their way that a walker turns around (about arm's length)
walker_half_width: 0.3      # m either side of a walker's line that puts an obstacle in their way (shoulders)
walker_outline: 0.3         # m ahead of a walker in which static points are their own outline, not a wall
walking_speed: 1.0          # m/s a walker's lane is taken at, at least (a walker turning is measured slow)
crossing_memory: 6.0        # s a place someone crossed the path stays out of bounds to stand in (they walk back)
crossing_cell: 0.1          # m, the grid those places are kept in
crossing_along_path_cosine: 0.8  # |cos| of the angle to the path above which someone walks along it, not across
obstacle_timeout: 1.0       # s after which a sensor's points (depth, scan, virtual_scan) no longer block
# The world model's stored points (world_points) near the robot block as well, and do not time out: a table top
# beside or below the Kinect's view is still there. People seen walking are not stored (world model: ignore_moving).
check_virtual_scan: false   # true: the grid fusion's virtual scan blocks too (its 5 cm cells read a path planned
                            # robot_radius from a table's edge as blocked; world_points hold the same memory at 1 cm)
# Per sensor (default obstacle_timeout): obstacle_points_timeout, scan_timeout, virtual_scan_timeout (s)
# Obstacle tracker, one per sensor: who walks and how fast (live: cell size, min speed, max object size)
tracker_cell_size: 0.1        # m; points in touching cells are one object: a person's outline holds together
tracker_max_object_size: 1.0  # m, bounding-box diagonal; bigger objects (walls, rows of chairs) are static
tracker_max_speed: 2.5        # m/s an object may move between frames and still be the same one (a brisk walk)
tracker_min_speed: 0.3        # m/s; slower objects are static: a wall's centroid creeps as more of it is seen
tracker_history: 0.5          # s of centroids fitted for the velocity; longer is smoother but later
tracker_coast_time: 3.0       # s someone no longer seen is predicted on (round the robot's side, out of view)
# move_base action (server /move_base)
max_plan_failures: 5        # failed plans in a row before a first path: ABORTED (no path / start in collision)
