// Points that clustering left as noise, grouped by distance: a thin obstacle (a chair leg, a post, the
// bottom edge of a door) leaves fewer stored points than a core point needs, yet it is real and must be
// avoided. The polygonizer gives every group of several such points a small polygon.
#pragma once

#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

/// Groups of `points` whose members are chained by steps of at most `radius` (m, > 0); only groups with at
/// least `min_points` members are returned, each in input order, ordered by their first member. Expected
/// O(n) time (a hash grid of cell size `radius`).
std::vector<Points2> groupNearbyPoints(const Points2& points, double radius, size_t min_points);

/// Every point widened to the square of half side `padding` (m, >= 0) around it: the four corners of each
/// (shared corners once, sorted by x then y), so a single point or a line of points hulls to an area.
Points2 paddedCorners(const Points2& points, double padding);

}  // namespace depth_polygon_nav
