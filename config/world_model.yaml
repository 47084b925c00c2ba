# Defaults of the world model and polygonizer nodelets (launch/world_model.launch loads this file).
# The live ones (cfg/WorldModel.cfg, cfg/Polygonizer.cfg) start from these and can be changed with
# dynamic_reconfigure while watching rviz; a refused change keeps the old values.
world_model:
  mode: FRA              # FRA: remove what the frame sees, then add; AWR: add only (thesis 3.1.6)
  resolution: 0.01       # m, dedup grid; one point per cell; 0 keeps every point
  window_radius: 10.0    # m around the robot; 0 keeps points at any distance
  max_points: 200000     # beyond it the points farthest from the robot are dropped
  decay_time: 0.3        # s a stored point in sensed free space (Kinect view, laser beams) survives unconfirmed
  clear_with_scan: false # true: the laser's beams forget stored points; it passes under tables the Kinect sees
  ignore_moving: true    # people seen walking are not stored (no trail, no detour); the avoidance predicts them
  # The tracker that tells who walks (as the Avoidance nodelet's; live: cell size, min speed, max object size)
  tracker_cell_size: 0.1        # m; points in touching cells are one object: a person's outline holds together
  tracker_max_object_size: 1.0  # m, bounding-box diagonal; bigger objects (walls, rows of chairs) are static at once
  tracker_max_speed: 2.5        # m/s an object may move between frames and still be the same one (a brisk walk)
  tracker_min_speed: 0.3        # m/s; slower objects are static: a wall's centroid creeps as more of it is seen
  tracker_history: 0.5          # s of centroids fitted for the velocity; longer is smoother but later
  tracker_coast_time: 3.0       # s someone no longer seen is predicted on (round the robot's side, out of view)
  laser_clear_margin: 0.05  # m short of a laser hit where its beam stops freeing space
  # fixed_frame: the launch files\' fixed_frame arg (default odom, REP-105)
  robot_frame: base_footprint
  tf_timeout: 0.05       # s a cloud waits (queued) for world -> robot at its stamp; then the last known position
  publish_rate: 0.0      # Hz; 0 publishes world_points after every update that changed it
  queue_size: 10         # clouds and footprints waiting for their partner of the same stamp

polygonizer:
  clustering: depth_polygon_nav/DbscanClustering
  hull: depth_polygon_nav/ConcaveHull
  max_rate: 30.0         # Hz, at most this many runs per second (the Kinect's rate), only on new points or settings
  min_cluster_size: 3    # smaller clusters get no polygon
  max_polygon_extent: 1.5  # m; a larger cluster (walls around the robot) is hulled per tile of this size
  # Noise to DBSCAN is not nothing: a chair leg or a post leaves fewer stored points than N_min. Noise points
  # within noise_radius of each other are grouped; a group of noise_min_points or more gets a small polygon
  # (its points widened by noise_padding), so the path keeps robot_radius from it. A lone point gets none.
  noise_radius: 0.05     # m; 0 = noise points get no polygons
  noise_min_points: 2
  noise_padding: 0.005   # m, half a world model cell: a stored point stands for its cell
  # Strategy settings under ~<class_name_in_snake_case>/; eps, min_points and max_edge are live as ~eps, ...
  dbscan_clustering:
    eps: 0.0             # m; 0 estimates it per run by eq. 3.16
    min_points: 10       # N_min, as the thesis settled on
  concave_hull:
    max_edge: 0.1        # m; hull edges longer than this are bent inwards through a data point
  smoothing:             # live as ~min_vertex_distance, ... (seeded from here)
    min_vertex_distance: 0.01
    collinear_tolerance: 0.005
    douglas_peucker_tolerance: 0.0
