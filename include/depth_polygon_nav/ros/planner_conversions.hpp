// Planner messages <-> core types: line/arc paths, sampled nav_msgs/Path, rviz markers.
#pragma once

#include <nav_msgs/Path.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include "depth_polygon_nav/LineArcPath.h"
#include "depth_polygon_nav/planning/path.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav::ros_conv {

LineArcPath toMsg(const Path& path, const std_msgs::Header& header, double length, double clearance);
/// Throws InputError for an unknown piece type.
Path fromMsg(const LineArcPath& msg);
/// Poses every `spacing` metres along the path (arcs sampled), heading along the path; empty path -> no poses.
/// At most kMaxPathSamples + 1 + one per piece (what a path of the Planner's max_path_length needs at its
/// path_spacing); InputError beyond, before anything is allocated.
nav_msgs::Path toNavPath(const Path& path, const std_msgs::Header& header, double spacing);
/// Grown vertex circles, explored graph edges (when present) and the path; replaces the previous set.
visualization_msgs::MarkerArray plannerMarkers(const PlanResult& result, const std_msgs::Header& header,
                                               double spacing);

}  // namespace depth_polygon_nav::ros_conv
