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

  size_t cells() const { return static_cast<size_t>(width_ * height_); }
  int64_t columns() const { return width_; }
  int64_t rows() const { return height_; }
  double cellSize() const { return cell_; }
  /// Slack around every covered region, far above the rounding of segmentsIntersect and of the coordinates
  /// computed here, so a region's cells hold every point the exact predicates could find touching it.
  double margin() const { return margin_; }

  /// The lower left corner of a cell; its side is cellSize().
  Point2 cellCorner(size_t index) const {
    const auto c = static_cast<int64_t>(index) % width_, r = static_cast<int64_t>(index) / width_;
    return Point2(lo_x_ + static_cast<double>(c) * cell_, lo_y_ + static_cast<double>(r) * cell_);
  }

  /// Cell index of a point (points outside the box go to the nearest border cell).
  size_t indexOf(const Point2& p) const { return static_cast<size_t>(row(p.y()) * width_ + column(p.x())); }

  /// Calls f(cell index) once for every cell that comes within margin() of the convex polygon v[0..n)
  /// (n = 1: a point, n = 2: a segment; vertices in either order), until f returns true; returns whether it did.
  /// A region within 2 x 2 cells gets every cell of its bounding box; the same region always the same cells.
  template <class F>
  bool forCellsCovering(const Point2* v, int n, F&& f) const {
    Point2 lo = v[0], hi = v[0];
    for (int k = 1; k < n; ++k) {
      lo = lo.cwiseMin(v[k]);
      hi = hi.cwiseMax(v[k]);
    }
    const int64_t r0 = row(lo.y() - margin_), r1 = row(hi.y() + margin_);
    const int64_t bc0 = column(lo.x() - margin_), bc1 = column(hi.x() + margin_);
    if ((r1 - r0 + 1) * (bc1 - bc0 + 1) <= 4) {  // a small region: its bounding box's cells
      for (int64_t r = r0; r <= r1; ++r)
        for (int64_t c = bc0; c <= bc1; ++c)
          if (f(static_cast<size_t>(r * width_ + c))) return true;
      return false;
    }
    for (int64_t r = r0; r <= r1; ++r) {
      // The band of row r (widened by the margin) cuts the polygon in a convex piece whose x extent is that
      // of its edges' pieces inside the band; the first and last rows are open towards the outside.
      const double b0 = r == 0 ? -HUGE_VAL : lo_y_ + static_cast<double>(r) * cell_ - margin_;
      const double b1 = r == height_ - 1 ? HUGE_VAL : lo_y_ + static_cast<double>(r + 1) * cell_ + margin_;
      double x_lo = HUGE_VAL, x_hi = -HUGE_VAL;
      for (int k = 0; k < n; ++k) {
        const Point2& p = v[k];
        const Point2& q = v[(k + 1) % n];
        clipToBand(p, q, b0, b1, x_lo, x_hi);
        if (n <= 2) break;  // a segment has one edge, a point none
      }
      if (x_lo > x_hi) continue;
      const int64_t c0 = column(x_lo - margin_), c1 = column(x_hi + margin_);
      const int64_t base = r * width_;
      for (int64_t c = c0; c <= c1; ++c)
        if (f(static_cast<size_t>(base + c))) return true;
    }
    return false;
  }

 private:
  int64_t column(double x) const { return clampIndex((x - lo_x_) / cell_, width_); }
  int64_t row(double y) const { return clampIndex((y - lo_y_) / cell_, height_); }
  static int64_t clampIndex(double t, int64_t count) {
    if (!(t >= 0.0)) return 0;  // also NaN
    return t >= static_cast<double>(count - 1) ? count - 1 : static_cast<int64_t>(t);
  }
  /// Widens [x_lo, x_hi] by the x extent of the part of segment [p, q] with y in [b0, b1].
  static void clipToBand(const Point2& p, const Point2& q, double b0, double b1, double& x_lo, double& x_hi) {
    double t0 = 0.0, t1 = 1.0;
    const double dy = q.y() - p.y();
    if (dy == 0.0) {
      if (p.y() < b0 || p.y() > b1) return;
    } else {
      double s0 = (b0 - p.y()) / dy, s1 = (b1 - p.y()) / dy;
      if (s0 > s1) std::swap(s0, s1);
      t0 = std::max(t0, s0);
      t1 = std::min(t1, s1);
      if (t0 > t1) return;
    }
    const double dx = q.x() - p.x();
    const double xa = t0 == 0.0 ? p.x() : (t0 == 1.0 ? q.x() : p.x() + t0 * dx);
    const double xb = t1 == 1.0 ? q.x() : (t1 == 0.0 ? p.x() : p.x() + t1 * dx);
    x_lo = std::min({x_lo, xa, xb});
    x_hi = std::max({x_hi, xa, xb});
  }

  double lo_x_ = 0.0, lo_y_ = 0.0;
  double cell_ = 1.0;
  double margin_ = 0.0;
  int64_t width_ = 1, height_ = 1;
};

}  // namespace depth_polygon_nav
