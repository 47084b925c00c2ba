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
  if (points_.empty()) return out;
  // The extreme points in eight directions, counter-clockwise: a convex polygon inside the hull.
  uint32_t best[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  double value[8];
  auto projections = [](const Point2& p, double* v) {
    v[0] = p.x(), v[1] = p.x() + p.y(), v[2] = p.y(), v[3] = p.y() - p.x();
    for (int d = 0; d < 4; ++d) v[d + 4] = -v[d];
  };
  projections(points_[0], value);
  for (uint32_t s = 1; s < points_.size(); ++s) {
    double v[8];
    projections(points_[s], v);
    for (int d = 0; d < 8; ++d)
      if (v[d] > value[d]) value[d] = v[d], best[d] = s;
  }
  Points2 octagon;
  for (uint32_t b : best)
    if (octagon.empty() || (points_[b] != octagon.back() && points_[b] != points_[best[0]]))
      octagon.push_back(points_[b]);
  // Strictly inside it by a margin far above the rounding: strictly inside the hull, so no hull vertex.
  struct Line {
    double nx, ny, c;  // inside: nx x + ny y > c
  };
  std::vector<Line> lines;
  const Point2 lo = points_[best[4]].cwiseMin(points_[best[6]]), hi = points_[best[0]].cwiseMax(points_[best[2]]);
  const double scale = (hi - lo).maxCoeff() + lo.cwiseAbs().maxCoeff() + hi.cwiseAbs().maxCoeff();
  for (size_t i = 0; i < octagon.size() && octagon.size() >= 3; ++i) {
    const Point2 &a = octagon[i], &b = octagon[(i + 1) % octagon.size()];
    const Point2 n(a.y() - b.y(), b.x() - a.x());  // left normal of a->b
    lines.push_back({n.x(), n.y(), n.dot(a) + 1e-9 * scale * scale});
  }
  auto inside = [&](const Point2& p) {
    for (const Line& l : lines)
      if (!(l.nx * p.x() + l.ny * p.y() > l.c)) return false;
    return !lines.empty();
  };
  const double side = layout_.cellSize();
  for (size_t cell = 0; cell < layout_.cells(); ++cell) {
    if (begin(cell) == end(cell)) continue;
    if (!layout_.onBorder(cell)) {
      const Point2 c = layout_.cellCorner(cell);
      if (inside(c) && inside(c + Point2(side, 0)) && inside(c + Point2(0, side)) && inside(c + Point2(side, side)))
        continue;
    }
    for (uint32_t s = begin(cell); s < end(cell); ++s)
      if (!inside(points_[s])) out.emplace_back(points_[s].x(), points_[s].y());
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
