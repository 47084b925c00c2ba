<library path="lib/libdepth_polygon_nav_nodelets">
  <class name="depth_polygon_nav/WorldModel" type="depth_polygon_nav::WorldModelNodelet"
         base_class_type="nodelet::Nodelet">
    <description>World model of 2D obstacle points (thesis 3.1.6): FRA or AWR updates from obstacle_points
      and view_footprint, deduplicated and windowed around the robot; publishes world_points; ~clear, ~save,
      ~load services.</description>
  </class>
  <class name="depth_polygon_nav/Polygonizer" type="depth_polygon_nav::PolygonizerNodelet"
         base_class_type="nodelet::Nodelet">
    <description>world_points -> clusters -> hulls -> smoothed polygons (thesis 3.1.4-3.1.6) with the
      clustering and hull strategies named by the parameters clustering and hull; publishes polygons and
      polygon_markers.</description>
  </class>
  <class name="depth_polygon_nav/DepthToPoints" type="depth_polygon_nav::DepthToPointsNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Depth image + camera_info -> obstacle points (PointCloud2) and view footprint in the world frame.</description>
  </class>
  <class name="depth_polygon_nav/HeadTf" type="depth_polygon_nav::HeadTfNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Broadcasts the robot's pan/tilt head on tf: base_footprint -> base_link -> ptu -> camera.</description>
  </class>
  <class name="depth_polygon_nav/Planner" type="depth_polygon_nav::PlannerNodelet" base_class_type="nodelet::Nodelet">
    <description>Plans line/arc paths on the latest obstacle polygons (planner plugin by name), replanning on
      new polygons and goals; publishes plan, plan_segments, planner_markers; service ~plan.</description>
  </class>
  <class name="depth_polygon_nav/GridFusion" type="depth_polygon_nav::GridFusionNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Kinect obstacles + 2D laser -> fused occupancy grid and a virtual laser scan (thesis 5.2).</description>
  </class>
  <class name="depth_polygon_nav/Avoidance" type="depth_polygon_nav::AvoidanceNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Obstacle avoidance loop (thesis 4.4.5): follows plan_segments with pure pursuit, checks the
      path ahead against obstacle_points, stops and waits for the next plan when it is blocked, resumes the
      old path when the blockage goes away; publishes cmd_vel and ~state.</description>
  </class>
  <class name="depth_polygon_nav/FreenectDriver" type="depth_polygon_nav::FreenectDriverNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Kinect driver over libfreenect: 16UC1 depth (mm) with camera_info, the tilt motor (command and
      joint state) and the accelerometer (Imu); reopens the device after an unplug.</description>
  </class>
</library>
