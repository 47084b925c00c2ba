<library path="lib/libdepth_polygon_nav_nodelets">
  <class name="depth_polygon_nav/DepthToPoints" type="depth_polygon_nav::DepthToPointsNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Depth image + camera_info -> obstacle points (PointCloud2) and view footprint in the world frame.</description>
  </class>
  <class name="depth_polygon_nav/HeadTf" type="depth_polygon_nav::HeadTfNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Broadcasts the robot's pan/tilt head on tf: base_footprint -> base_link -> ptu -> camera.</description>
  </class>
  <class name="depth_polygon_nav/GridFusion" type="depth_polygon_nav::GridFusionNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Kinect obstacles + 2D laser -> fused occupancy grid and a virtual laser scan (thesis 5.2).</description>
  </class>
</library>
