// Hull strategies exported to pluginlib (declared in hull_plugins.xml).
#include <pluginlib/class_list_macros.hpp>

#include "depth_polygon_nav/hull/alpha_shape.hpp"
#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/hull/convex_hull.hpp"

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::ConvexHull, depth_polygon_nav::HullStrategy)
PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::ConcaveHull, depth_polygon_nav::HullStrategy)
PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::AlphaShape, depth_polygon_nav::HullStrategy)
