<library path="lib/libdepth_polygon_nav_nodelets">
  <class name="depth_polygon_nav/WorldModel" type="depth_polygon_nav::WorldModelNodelet"
         base_class_type="nodelet::Nodelet">
    <description>World model of 2D obstacle points (thesis 3.1.6): FRA or AWR updates from obstacle_points
      and view_footprint, deduplicated and windowed around the robot; publishes world_points; ~clear, ~save,
      ~load services.</description>
  </class>
</library>
