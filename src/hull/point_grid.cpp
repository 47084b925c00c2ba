#include "depth_polygon_nav/hull/point_grid.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>

#include <algorithm>
#include <iterator>

namespace depth_polygon_nav {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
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

  // Counting sort by cell, then duplicates merged within each cell (equal points share a cell).
  std::vector<uint32_t> cell_of(input.size());
  start_.assign(layout_.cells() + 1, 0);
  for (size_t k = 0; k < input.size(); ++k) {
    if (!isFinite(input[k])) continue;
    cell_of[k] = static_cast<uint32_t>(layout_.indexOf(input[k]));
    ++start_[cell_of[k] + 1];
  }
  for (size_t c = 0; c + 1 < start_.size(); ++c) start_[c + 1] += start_[c];
  points_.resize(n);
  {
    std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
    for (size_t k = 0; k < input.size(); ++k)
      if (isFinite(input[k])) points_[fill[cell_of[k]]++] = input[k];
  }
  constexpr uint32_t kCompareAll = 24;  // up to this many points a cell compares all pairs, beyond it sorts
  uint32_t kept = 0, from = 0;
  for (size_t c = 0; c + 1 < start_.size(); ++c) {
    const uint32_t to = start_[c + 1];
    start_[c] = kept;
    if (to - from > kCompareAll)
      std::sort(points_.begin() + from, points_.begin() + to,
                [](const Point2& a, const Point2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    for (uint32_t s = from; s < to; ++s) {
      const Point2 p = points_[s];
      bool seen = false;
      if (to - from > kCompareAll)
        seen = s > from && p == points_[kept - 1];
      else
        for (uint32_t t = start_[c]; t < kept && !seen; ++t) seen = points_[t] == p;
      if (!seen) points_[kept++] = p;
    }
    from = to;
  }
  points_.resize(kept);
  start_.back() = static_cast<uint32_t>(points_.size());
}

uint32_t PointGrid::slotOf(const Point2& p) const {
  const size_t cell = layout_.indexOf(p);
  for (uint32_t s = begin(cell); s < end(cell); ++s)
    if (points_[s] == p) return s;
  return static_cast<uint32_t>(points_.size());  // not reached for one of the points
}

std::vector<Kernel::Point_2> PointGrid::hullCandidates() const {
  std::vector<Kernel::Point_2> out;
  const auto columns = static_cast<size_t>(layout_.columns()), rows = static_cast<size_t>(layout_.rows());
  // The lowest and highest point of each column of cells, the leftmost and rightmost of each row.
  constexpr uint32_t kNone = UINT32_MAX;
  std::vector<uint32_t> bottom(columns, kNone), top(columns, kNone), left(rows, kNone), right(rows, kNone);
  for (size_t cell = 0; cell < layout_.cells(); ++cell) {
    const size_t c = cell % columns, r = cell / columns;
    for (uint32_t s = begin(cell); s < end(cell); ++s) {
      const Point2& p = points_[s];
      if (bottom[c] == kNone || p.y() < points_[bottom[c]].y()) bottom[c] = s;
      if (top[c] == kNone || p.y() > points_[top[c]].y()) top[c] = s;
      if (left[r] == kNone || p.x() < points_[left[r]].x()) left[r] = s;
      if (right[r] == kNone || p.x() > points_[right[r]].x()) right[r] = s;
    }
  }
  // A point strictly left of every edge of the closed path through four input points (by a margin far above
  // the rounding) is strictly inside their convex hull, so neither a vertex of the hull nor on its boundary.
  // The paths: the columns' extremes on either side of the point's column, and the rows' above and below.
  const Point2 lo = layout_.cellCorner(0);
  const double extent = layout_.cellSize() * static_cast<double>(std::max(columns, rows));
  const double margin = 1e-9 * extent * (extent + lo.cwiseAbs().maxCoeff());  // cross() differences first
  auto enclosed = [&](const Point2& p, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    if (a == kNone || c == kNone) return false;  // b and d are set with them
    const uint32_t path[4] = {a, b, c, d};
    for (int k = 0; k < 4; ++k)
      if (!(cross(points_[path[k]], points_[path[(k + 1) % 4]], p) > margin)) return false;
    return true;
  };
  for (size_t cell = 0; cell < layout_.cells(); ++cell) {
    const size_t c = cell % columns, r = cell / columns;
    for (uint32_t s = begin(cell); s < end(cell); ++s) {
      const Point2& p = points_[s];
      if (c > 0 && c + 1 < columns && enclosed(p, bottom[c - 1], bottom[c + 1], top[c + 1], top[c - 1])) continue;
      if (r > 0 && r + 1 < rows && enclosed(p, left[r - 1], right[r - 1], right[r + 1], left[r + 1])) continue;
      out.emplace_back(p.x(), p.y());
    }
  }
  return out;
}

std::vector<uint32_t> PointGrid::convexRing() const {
  std::vector<Kernel::Point_2> in = hullCandidates(), hull;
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
