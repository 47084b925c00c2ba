#include "depth_polygon_nav/avoidance/path_blockers.hpp"

#include <algorithm>

namespace depth_polygon_nav {

Points2 pathBlockers(const Points2& obstacles, const Point2& robot, double keep_out, double reach,
                     PointThinning& thinning, size_t max_points) {
  Points2 near;
  for (const Point2& q : obstacles) {
    const double d = (q - robot).norm();
    if (d <= reach && d > keep_out) near.push_back(q);
  }
  std::sort(near.begin(), near.end(),
            [&](const Point2& a, const Point2& b) { return (a - robot).squaredNorm() < (b - robot).squaredNorm(); });
  Points2 blockers = thinning.thin(near);  // keeps the first point of each cell: the nearest
  if (blockers.size() > max_points) blockers.resize(max_points);
  return blockers;
}

}  // namespace depth_polygon_nav
