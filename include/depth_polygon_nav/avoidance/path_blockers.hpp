// Which of the static points the sensors see are sent to the Planner after a stop (path_blockers): what stands
// around the robot may be unknown to the Planner (a laser-only obstacle, or one the world model has not stored
// yet), which would plan the same blocked path again.
#pragma once

#include <cstddef>

#include "depth_polygon_nav/avoidance/point_thinning.hpp"
#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

/// The points of `obstacles` farther than `keep_out` from `robot` (inside the robot's own disc they cannot be
/// planned around) and at most `reach` from it, nearest first, one per cell of `thinning` (the Planner's squares'
/// size), at most `max_points` (the nearest).
Points2 pathBlockers(const Points2& obstacles, const Point2& robot, double keep_out, double reach,
                     PointThinning& thinning, size_t max_points);

}  // namespace depth_polygon_nav
