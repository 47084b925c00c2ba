// Planner plugins: registration only, the classes live in the core library.
#include <pluginlib/class_list_macros.hpp>

#include "depth_polygon_nav/planning/grid_astar_planner.hpp"
#include "depth_polygon_nav/planning/ompl_planner.hpp"
#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::TangentVisibilityPlanner, depth_polygon_nav::PlannerStrategy)
PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::OmplPlanner, depth_polygon_nav::PlannerStrategy)
PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::GridAStarPlanner, depth_polygon_nav::PlannerStrategy)
