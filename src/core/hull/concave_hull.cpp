#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "depth_polygon_nav/core/hulls.hpp"
#include "depth_polygon_nav/core/polygon_ops.hpp"

namespace depth_polygon_nav {

Points2 concaveHull(const Points2& input, double max_edge) {
  const Points2 points = distinctFinitePoints(input);
  Points2 ring = convexHullWithBoundaryPoints(points);
  if (ring.size() < 3) return ring;
  std::reverse(ring.begin(), ring.end());  // clockwise, as hullfit works: the interior is right of each edge

  std::vector<bool> on_hull(points.size(), false);
  for (size_t k = 0; k < points.size(); ++k)
    for (const auto& v : ring)
      if (points[k] == v) on_hull[k] = true;

  const double max2 = max_edge * max_edge;
  for (size_t i = 0; i < ring.size();) {
    const size_t j = (i + 1) % ring.size();
    const Point2 a = ring[i], b = ring[j];
    const Point2 ab = b - a;
    const double len2 = ab.squaredNorm();
    if (len2 <= max2) {
      ++i;
      continue;
    }
    // The point with the smallest clockwise angle from a->b, nearer to a than b is.
    size_t best = points.size();
    double best_angle = std::numeric_limits<double>::infinity(), best_d2 = 0.0;
    for (size_t k = 0; k < points.size(); ++k) {
      if (on_hull[k]) continue;
      const Point2 ac = points[k] - a;
      const double d2 = ac.squaredNorm();
      if (d2 >= len2) continue;
      const double cw = -(ab.x() * ac.y() - ab.y() * ac.x());  // > 0: right of a->b, inside
      const double angle = std::atan2(cw, ab.dot(ac));
      if (angle < 0.0) continue;
      if (angle < best_angle || (angle == best_angle && d2 < best_d2)) {
        best = k;
        best_angle = angle;
        best_d2 = d2;
      }
    }
    if (best == points.size()) {
      ++i;
      continue;
    }
    const Point2 c = points[best];
    // Guard: the two new edges may only meet the ring at a and b.
    if (segmentCrossesRing(ring, a, c, i, i) || segmentCrossesRing(ring, c, b, j, j)) {
      ++i;
      continue;
    }
    ring.insert(ring.begin() + static_cast<long>(i) + 1, c);
    on_hull[best] = true;
    // Stay on i: the new edge a->c may itself be too long.
  }
  std::reverse(ring.begin(), ring.end());
  return ring;
}

void ConcaveHullStrategy::onInitialize(const ParameterSource& params) {
  max_edge_ = params.get("max_edge", max_edge_);
  if (!std::isfinite(max_edge_) || max_edge_ <= 0.0)
    throw ParameterError("parameter 'max_edge' must be > 0, got " + std::to_string(max_edge_));
}

Polygon ConcaveHullStrategy::hull(const Points2& points) const {
  Polygon poly;
  poly.vertices = concaveHull(points, max_edge_);
  return poly;
}

}  // namespace depth_polygon_nav
