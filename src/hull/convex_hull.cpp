#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <vector>

#include "depth_polygon_nav/hull/convex_hull.hpp"
#include "depth_polygon_nav/hull/point_grid.hpp"

namespace depth_polygon_nav {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

Points2 distinctFinitePoints(const Points2& points) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < points.size(); ++i)
    if (isFinite(points[i])) idx.push_back(i);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
    return points[a].x() < points[b].x() || (points[a].x() == points[b].x() && points[a].y() < points[b].y());
  });
  std::vector<bool> keep(points.size(), false);
  for (size_t k = 0; k < idx.size(); ++k)
    if (k == 0 || points[idx[k]] != points[idx[k - 1]]) keep[idx[k]] = true;
  Points2 out;
  for (size_t i = 0; i < points.size(); ++i)
    if (keep[i]) out.push_back(points[i]);
  return out;
}

Points2 convexHull(const Points2& points) {
  std::vector<Kernel::Point_2> in, out;
  in.reserve(points.size());
  for (const auto& p : points)
    if (isFinite(p)) in.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));  // counter-clockwise
  Points2 ring;
  for (const auto& p : out) ring.emplace_back(p.x(), p.y());
  return ring;
}

Points2 convexHullWithBoundaryPoints(const Points2& points) {
  const PointGrid grid(points);
  Points2 ring;
  for (uint32_t s : grid.convexRing()) ring.push_back(grid.points()[s]);
  return ring;
}

Polygon ConvexHull::hull(const Points2& points) const {
  Polygon poly;
  poly.vertices = convexHull(points);
  return poly;
}

}  // namespace depth_polygon_nav
