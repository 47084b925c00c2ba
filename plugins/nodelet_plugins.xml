<library path="lib/libdepth_polygon_nav_nodelets">
  <class name="depth_polygon_nav/Planner" type="depth_polygon_nav::PlannerNodelet" base_class_type="nodelet::Nodelet">
    <description>Plans line/arc paths on the latest obstacle polygons (planner plugin by name), replanning on
      new polygons and goals; publishes plan, plan_segments, planner_markers; service ~plan.</description>
  </class>
</library>
