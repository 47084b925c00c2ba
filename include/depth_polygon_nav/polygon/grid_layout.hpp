// A uniform grid of square cells over a box, and the cells a convex region covers: the spatial index under
// the ring guard (indexed_ring.hpp) and the hulls' point buckets (hull/point_grid.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

class GridLayout {
 public:
  GridLayout() = default;
  /// Cells of side at least `cell` covering [lo, hi]; the side grows until there are at most max_cells (>= 1)
  /// cells. A box that is not finite, or a side that is not positive and finite, gives one cell for everything.
  GridLayout(const Point2& lo, const Point2& hi, double cell, size_t max_cells);

  size_t cells() const { return static_cast<size_t>(count_[0] * count_[1]); }
  int64_t columns() const { return count_[0]; }
  int64_t rows() const { return count_[1]; }
  double cellSize() const { return cell_; }
  /// Slack around every covered region, far above the rounding of segmentsIntersect and of the coordinates
  /// computed here, so a region's cells hold every point the exact predicates could find touching it.
  double margin() const { return margin_; }

  /// The lower left corner of a cell; its side is cellSize().
  Point2 cellCorner(size_t cell) const {
    const auto c = static_cast<int64_t>(cell) % count_[0], r = static_cast<int64_t>(cell) / count_[0];
    return Point2(lo_[0] + static_cast<double>(c) * cell_, lo_[1] + static_cast<double>(r) * cell_);
  }

  /// Cell index of a point (points outside the box go to the nearest border cell).
  size_t indexOf(const Point2& p) const { return static_cast<size_t>(row(p.y()) * count_[0] + column(p.x())); }

  /// Calls f(cell index) once for every cell that comes within margin() of the convex polygon v[0..n)
  /// (n = 1: a point, n = 2: a segment; vertices in either order), until f returns true; returns whether it did.
  /// A region within 2 x 2 cells gets every cell of its bounding box; the same region always the same cells
  /// (what a segment was filed under, erasing it finds again).
  template <class F>
  bool forCellsCovering(const Point2* v, int n, F&& f) const {
    Point2 lo = v[0], hi = v[0];
    for (int k = 1; k < n; ++k) {
      lo = lo.cwiseMin(v[k]);
      hi = hi.cwiseMax(v[k]);
    }
    const int64_t r0 = index(1, lo.y() - margin_), r1 = index(1, hi.y() + margin_);
    const int64_t c0 = index(0, lo.x() - margin_), c1 = index(0, hi.x() + margin_);
    if ((r1 - r0 + 1) * (c1 - c0 + 1) <= 4) {  // a small region: its bounding box's cells
      for (int64_t r = r0; r <= r1; ++r)
        for (int64_t c = c0; c <= c1; ++c)
          if (f(static_cast<size_t>(r * count_[0] + c))) return true;
      return false;
    }
    // Bands across the shorter side of the box: fewer bands to clip the polygon to.
    return r1 - r0 <= c1 - c0 ? sweep(1, r0, r1, v, n, f) : sweep(0, c0, c1, v, n, f);
  }

 private:
  int64_t column(double x) const { return index(0, x); }
  int64_t row(double y) const { return index(1, y); }
  /// The cell coordinate along axis (0: x, 1: y), clamped to the grid.
  int64_t index(int axis, double x) const {
    const double t = (x - lo_[axis]) / cell_;
    if (!(t >= 0.0)) return 0;  // also NaN
    return t >= static_cast<double>(count_[axis] - 1) ? count_[axis] - 1 : static_cast<int64_t>(t);
  }

  /// Bands b0..b1 of cells along `axis` (1: rows, 0: columns); in each, the cells across it that the polygon's
  /// piece inside the band (widened by the margin) spans. The first and last bands are open towards the outside.
  template <class F>
  bool sweep(int axis, int64_t b0, int64_t b1, const Point2* v, int n, F& f) const {
    const int across = 1 - axis;
    const int64_t band_stride = axis == 1 ? count_[0] : 1, cell_stride = axis == 1 ? 1 : count_[0];
    for (int64_t b = b0; b <= b1; ++b) {
      const double lo = b == 0 ? -HUGE_VAL : lo_[axis] + static_cast<double>(b) * cell_ - margin_;
      const double hi = b == count_[axis] - 1 ? HUGE_VAL : lo_[axis] + static_cast<double>(b + 1) * cell_ + margin_;
      double from = HUGE_VAL, to = -HUGE_VAL;
      for (int k = 0; k < n; ++k) {
        clipToBand(v[k], v[(k + 1) % n], axis, lo, hi, from, to);
        if (n <= 2) break;  // a segment has one edge, a point none
      }
      if (from > to) continue;
      const int64_t c0 = index(across, from - margin_), c1 = index(across, to + margin_);
      for (int64_t c = c0; c <= c1; ++c)
        if (f(static_cast<size_t>(b * band_stride + c * cell_stride))) return true;
    }
    return false;
  }

  /// Widens [from, to] by the extent across `axis` of the part of segment [p, q] with p[axis] in [lo, hi].
  static void clipToBand(const Point2& p, const Point2& q, int axis, double lo, double hi, double& from, double& to) {
    const int across = 1 - axis;
    double t0 = 0.0, t1 = 1.0;
    const double d = q[axis] - p[axis];
    if (d == 0.0) {
      if (p[axis] < lo || p[axis] > hi) return;
    } else {
      double s0 = (lo - p[axis]) / d, s1 = (hi - p[axis]) / d;
      if (s0 > s1) std::swap(s0, s1);
      t0 = std::max(t0, s0);
      t1 = std::min(t1, s1);
      if (t0 > t1) return;
    }
    const double e = q[across] - p[across];
    const double xa = t0 == 0.0 ? p[across] : (t0 == 1.0 ? q[across] : p[across] + t0 * e);
    const double xb = t1 == 1.0 ? q[across] : (t1 == 0.0 ? p[across] : p[across] + t1 * e);
    from = std::min({from, xa, xb});
    to = std::max({to, xa, xb});
  }

  double lo_[2] = {0.0, 0.0};
  double cell_ = 1.0;
  double margin_ = 0.0;
  int64_t count_[2] = {1, 1};  ///< columns, rows
};

}  // namespace depth_polygon_nav
