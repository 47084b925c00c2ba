<library path="lib/libdepth_polygon_nav_plugins">
  <class name="depth_polygon_nav/ConvexHull" type="depth_polygon_nav::ConvexHull"
         base_class_type="depth_polygon_nav::HullStrategy">
    <description>Convex hull (CGAL), counter-clockwise; contains every point. No parameters.</description>
  </class>
  <class name="depth_polygon_nav/ConcaveHull" type="depth_polygon_nav::ConcaveHull"
         base_class_type="depth_polygon_nav::HullStrategy">
    <description>The thesis's hullfit concave hull, simple and counter-clockwise, containing every point.
      Parameter: max_edge [m] (default 0.1).</description>
  </class>
  <class name="depth_polygon_nav/AlphaShape" type="depth_polygon_nav::AlphaShape"
         base_class_type="depth_polygon_nav::HullStrategy">
    <description>Outer boundary of the CGAL alpha shape, simple and counter-clockwise. Parameter:
      alpha_radius [m] (default 0 = smallest alpha giving one simple outline around every point).</description>
  </class>
</library>
