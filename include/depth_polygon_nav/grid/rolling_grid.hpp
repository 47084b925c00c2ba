// A fixed-size grid window that travels with the robot (thesis 5.2: the local grid maps m_lgm, m_lgmL,
// m_lgmK). Cells sit on one world lattice: cell (i, j) of a window whose origin is lattice cell (ox, oy)
// covers x in [(ox + i) r, (ox + i + 1) r) and likewise in y, so every window of the same resolution shares
// cell boundaries and two windows moved to the same origin compare cell by cell.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

using Cell = Eigen::Vector2i;

struct GridWindow {
  double resolution = 0.05;  ///< m per cell side
  int width = 200;           ///< cells along world x
  int height = 200;          ///< cells along world y
  Cell origin{0, 0};         ///< world lattice index of cell (0, 0)

  /// World position of the lower-left corner of cell (0, 0).
  Point2 originPoint() const { return origin.cast<double>() * resolution; }
  Point2 centrePoint() const { return originPoint() + 0.5 * resolution * Point2(width, height); }
  /// Window cell that holds p (may lie outside the window; see contains()).
  Cell cellOf(const Point2& p) const {
    return Cell(static_cast<int>(std::floor(p.x() / resolution)) - origin.x(),
                static_cast<int>(std::floor(p.y() / resolution)) - origin.y());
  }
  Point2 cellCentre(const Cell& c) const { return originPoint() + resolution * (c.cast<double>() + Point2(0.5, 0.5)); }
  bool contains(const Cell& c) const { return c.x() >= 0 && c.y() >= 0 && c.x() < width && c.y() < height; }
  size_t index(const Cell& c) const { return static_cast<size_t>(c.y()) * width + c.x(); }
  size_t size() const { return static_cast<size_t>(width) * height; }
  /// The origin that puts p in the window's middle cell.
  Cell originCentredOn(const Point2& p) const {
    return Cell(static_cast<int>(std::floor(p.x() / resolution)) - width / 2,
                static_cast<int>(std::floor(p.y() / resolution)) - height / 2);
  }
};

/// Row-major cells (row = y) of one GridWindow. moveTo() keeps the values of cells that stay inside.
template <class T>
class RollingGrid {
 public:
  RollingGrid(const GridWindow& window, T fill) : window_(window), fill_(fill), cells_(window.size(), fill) {}

  const GridWindow& window() const { return window_; }
  T& operator[](const Cell& c) { return cells_[window_.index(c)]; }
  const T& operator[](const Cell& c) const { return cells_[window_.index(c)]; }
  std::vector<T>& data() { return cells_; }
  const std::vector<T>& data() const { return cells_; }
  T fillValue() const { return fill_; }
  void reset() { std::fill(cells_.begin(), cells_.end(), fill_); }

  /// Shifts the window to lattice origin `origin`; cells that leave are forgotten, new ones get the fill value.
  void moveTo(const Cell& origin) {
    const Cell shift = origin - window_.origin;
    if (shift.isZero()) return;
    scratch_.assign(cells_.size(), fill_);
    const int w = window_.width, h = window_.height;
    const int x0 = std::max(0, -shift.x()), x1 = std::min(w, w - shift.x());  // new cells with an old source
    for (int y = std::max(0, -shift.y()); y < std::min(h, h - shift.y()); ++y) {
      if (x0 >= x1) break;
      const size_t from = static_cast<size_t>(y + shift.y()) * w + x0 + shift.x();
      std::copy(cells_.begin() + from, cells_.begin() + from + (x1 - x0),
                scratch_.begin() + static_cast<size_t>(y) * w + x0);
    }
    cells_.swap(scratch_);
    window_.origin = origin;
  }

 private:
  GridWindow window_;
  T fill_;
  std::vector<T> cells_;
  std::vector<T> scratch_;  ///< reused by moveTo()
};

}  // namespace depth_polygon_nav
