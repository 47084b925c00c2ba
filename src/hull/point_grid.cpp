#include "depth_polygon_nav/hull/point_grid.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <iterator>

namespace depth_polygon_nav {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

bool lessXY(const Point2& a, const Point2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); }
}  // namespace

PointGrid::PointGrid(const Points2& input) {
  size_t n = 0;
  Point2 lo(HUGE_VAL, HUGE_VAL), hi(-HUGE_VAL, -HUGE_VAL);
  for (const Point2& p : input) {
    if (!isFinite(p)) continue;
    ++n;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  start_.assign(2, 0);
  if (n == 0) return;
  const Point2 extent = hi - lo;
  finite_extent_ = std::isfinite(extent.squaredNorm());
  if (finite_extent_) {
    const double count = static_cast<double>(n), area = extent.x() * extent.y();
    const double cell = area > 0.0 ? 2.0 * std::sqrt(area / count) : 2.0 * extent.maxCoeff() / count;
    layout_ = GridLayout(lo, hi, cell, 4 * n + 16);
  }

  // Counting sort by cell, then each cell sorted by (x, y) so that duplicates are neighbours.
  std::vector<uint32_t> cell_of(input.size());
  start_.assign(layout_.cells() + 1, 0);
  for (size_t k = 0; k < input.size(); ++k) {
    if (!isFinite(input[k])) continue;
    cell_of[k] = static_cast<uint32_t>(layout_.indexOf(input[k]));
    ++start_[cell_of[k] + 1];
  }
  for (size_t c = 0; c + 1 < start_.size(); ++c) start_[c + 1] += start_[c];
  Points2 sorted(n);
  {
    std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
    for (size_t k = 0; k < input.size(); ++k)
      if (isFinite(input[k])) sorted[fill[cell_of[k]]++] = input[k];
  }
  points_.reserve(n);
  uint32_t from = 0;
  for (size_t c = 0; c + 1 < start_.size(); ++c) {
    const uint32_t to = start_[c + 1];
    std::sort(sorted.begin() + from, sorted.begin() + to, lessXY);
    start_[c] = static_cast<uint32_t>(points_.size());
    for (uint32_t s = from; s < to; ++s)
      if (s == from || sorted[s] != sorted[s - 1]) points_.push_back(sorted[s]);
    from = to;
  }
  start_.back() = static_cast<uint32_t>(points_.size());
}

uint32_t PointGrid::slotOf(const Point2& p) const {
  const size_t cell = layout_.indexOf(p);
  for (uint32_t s = begin(cell); s < end(cell); ++s)
    if (points_[s] == p) return s;
  return static_cast<uint32_t>(points_.size());  // not reached for one of the points
}

std::vector<uint32_t> PointGrid::convexRing() const {
  std::vector<Kernel::Point_2> in, hull;
  in.reserve(points_.size());
  for (const auto& p : points_) in.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(hull));  // counter-clockwise
  std::vector<uint32_t> corners;
  corners.reserve(hull.size());
  for (const auto& p : hull) corners.push_back(slotOf(Point2(p.x(), p.y())));
  if (corners.size() < 3) return corners;

  std::vector<uint32_t> ring, on_edge;
  for (size_t i = 0; i < corners.size(); ++i) {
    const uint32_t ia = corners[i], ib = corners[(i + 1) % corners.size()];
    const Point2 ends[2] = {points_[ia], points_[ib]};
    const Point2 &a = ends[0], &b = ends[1];
    const Kernel::Point_2 ka(a.x(), a.y()), kb(b.x(), b.y());
    const Point2 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
    on_edge.clear();
    layout_.forCellsCovering(ends, 2, [&](size_t cell) {
      for (uint32_t s = begin(cell); s < end(cell); ++s) {
        const Point2& p = points_[s];
        if (p.x() < lo.x() || p.x() > hi.x() || p.y() < lo.y() || p.y() > hi.y() || s == ia || s == ib) continue;
        const Kernel::Point_2 kp(p.x(), p.y());
        if (CGAL::collinear(ka, kp, kb) && CGAL::collinear_are_strictly_ordered_along_line(ka, kp, kb))
          on_edge.push_back(s);
      }
      return false;
    });
    // Along the edge from a: x runs monotonically unless the edge is vertical.
    const bool by_x = a.x() != b.x();
    const bool up = by_x ? a.x() < b.x() : a.y() < b.y();
    std::sort(on_edge.begin(), on_edge.end(), [&](uint32_t l, uint32_t r) {
      const double vl = by_x ? points_[l].x() : points_[l].y(), vr = by_x ? points_[r].x() : points_[r].y();
      return up ? vl < vr : vl > vr;
    });
    ring.push_back(ia);
    ring.insert(ring.end(), on_edge.begin(), on_edge.end());
  }
  return ring;
}

}  // namespace depth_polygon_nav
