<library path="lib/libdepth_polygon_nav_plugins">
  <class name="depth_polygon_nav/TangentVisibilityPlanner" type="depth_polygon_nav::TangentVisibilityPlanner"
         base_class_type="depth_polygon_nav::PlannerStrategy">
    <description>Exact shortest path for a disc robot among polygons: tangents between grown convex-vertex
      circles joined by arcs, A* with the Euclidean heuristic, safeguard radius (thesis 4.4).</description>
  </class>
  <class name="depth_polygon_nav/OmplPlanner" type="depth_polygon_nav::OmplPlanner"
         base_class_type="depth_polygon_nav::PlannerStrategy">
    <description>OMPL planner chosen by name (RRTstar, PRMstar, BITstar, InformedRRTstar, RRTConnect) with an
      exact segment motion validator; polyline output.</description>
  </class>
  <class name="depth_polygon_nav/GridAStarPlanner" type="depth_polygon_nav::GridAStarPlanner"
         base_class_type="depth_polygon_nav::PlannerStrategy">
    <description>8-connected A* on an occupancy grid rasterised from the polygons inflated by the robot
      radius.</description>
  </class>
</library>
