#include "depth_polygon_nav/planning/blocker_polygons.hpp"

#include <algorithm>

namespace depth_polygon_nav {

Polygons blockerPolygons(const Points2& points, double half, int first_id) {
  Polygons out;
  if (!(half > 0.0)) return out;
  const size_t n = std::min(points.size(), kMaxBlockerPoints);
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const Point2& p = points[i];
    if (!isFinite(p)) continue;
    Polygon square;
    square.id = first_id + static_cast<int>(i);
    square.vertices = {p + Point2(-half, -half), p + Point2(half, -half), p + Point2(half, half),
                       p + Point2(-half, half)};
    out.push_back(std::move(square));
  }
  return out;
}

}  // namespace depth_polygon_nav
