// Hull strategies exported to pluginlib (declared in hull_plugins.xml).
#include <pluginlib/class_list_macros.hpp>

#include "depth_polygon_nav/core/hulls.hpp"

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::ConvexHullStrategy, depth_polygon_nav::HullStrategy)
PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::ConcaveHullStrategy, depth_polygon_nav::HullStrategy)
PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::AlphaShapeStrategy, depth_polygon_nav::HullStrategy)
