# costmap_2d settings shared by move_base's global and local costmaps (loaded into both namespaces by
# config/peer/move_base.launch): the thesis robot as a 0.25 m disc, a VoxelLayer marked and cleared by the depth
# camera (a 4x decimated image through depth_image_proc's point_cloud_xyz) and by the laser, then inflation.
robot_radius: 0.25            # m, the P3-DX base as a disc (the simulator's and our planner's radius)
footprint_padding: 0.0
robot_base_frame: base_footprint
transform_tolerance: 0.5      # s
plugins:
  - {name: obstacle_layer, type: "costmap_2d::VoxelLayer"}
  - {name: inflation_layer, type: "costmap_2d::InflationLayer"}
obstacle_layer:
  enabled: true
  origin_z: 0.0
  z_resolution: 0.1           # m: 16 voxels cover the robot's height band up to 1.6 m
  z_voxels: 16
  unknown_threshold: 15
  mark_threshold: 0           # one marked voxel in a column makes the cell lethal
  combination_method: 1       # maximum with the layers below
  track_unknown_space: false  # unseen space is free: the robot starts knowing nothing
  footprint_clearing_enabled: true
  max_obstacle_height: 1.6
  publish_voxel_map: false
  observation_sources: laser depth depth_floor
  laser:                      # the planar laser 0.3 m above the floor, +-90 deg, 8 m
    data_type: LaserScan
    topic: /scan
    sensor_frame: laser
    marking: true
    clearing: true
    inf_is_valid: true        # the simulator reports beams that hit nothing as +inf (REP-117): clear along them
    obstacle_range: 5.0
    raytrace_range: 6.0
    min_obstacle_height: 0.0
    max_obstacle_height: 1.6
    expected_update_rate: 0.0
  depth:                      # the depth camera's points in the robot's height band mark and clear
    data_type: PointCloud2
    topic: /camera/depth_decimated/points
    marking: true
    clearing: true
    obstacle_range: 3.5       # m: beyond it the Kinect's depth is too coarse
    raytrace_range: 4.0
    min_obstacle_height: 0.05 # m above the floor (floor noise below)
    max_obstacle_height: 1.5
    expected_update_rate: 0.0
  depth_floor:                # the same points down to the floor clear only: rays to the floor where someone
    data_type: PointCloud2    # stood or walked clear their voxels (the band above never sees the floor)
    topic: /camera/depth_decimated/points
    marking: false
    clearing: true
    raytrace_range: 4.0
    min_obstacle_height: -0.2
    max_obstacle_height: 1.5
    expected_update_rate: 0.0
inflation_layer:
  enabled: true
  inflation_radius: 0.55      # m: the robot's radius and 0.3 m in which cost falls off
  cost_scaling_factor: 5.0
