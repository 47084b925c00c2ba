// Points that stopped the robot as obstacles for the planner: the Avoidance nodelet sends the static points
// around it when something blocks its path (a laser-only obstacle, or one the world model has not stored), so
// the next plan goes around them instead of through them again. Each point becomes a small square.
#pragma once

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

/// At most this many points are taken (the first ones); the rest are left out.
constexpr size_t kMaxBlockerPoints = 500;

/// One counter-clockwise square of half side `half` (m, > 0) around each finite point, ids from `first_id` on.
Polygons blockerPolygons(const Points2& points, double half, int first_id);

}  // namespace depth_polygon_nav
