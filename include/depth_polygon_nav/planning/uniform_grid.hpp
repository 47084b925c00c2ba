// A uniform grid of square cells holding integer ids (polygon edges, polygons) by bounding box. Boxes and
// queries beyond the grid clamp to its border cells, so a query always sees every id that may matter (a
// superset, never a miss), however far out either lies. Ids are added and removed one at a time, which is
// what lets the obstacle field follow a changed polygon without a rebuild.
#pragma once

#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

struct Box2 {
  Point2 min = Point2::Constant(1e300);
  Point2 max = Point2::Constant(-1e300);
  void extend(const Point2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void extend(const Box2& b) {
    if (!b.valid()) return;
    extend(b.min);
    extend(b.max);
  }
  bool contains(const Point2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
  bool valid() const { return min.x() <= max.x(); }
  Box2 grown(double d) const { return {min - Point2::Constant(d), max + Point2::Constant(d)}; }
};

/// Lower bound of the distance between anything inside two boxes (0 when they overlap).
double boxGap(const Box2& a, const Box2& b);
/// Distance from a point to a box (0 inside).
double pointBoxDistance(const Point2& p, const Box2& b);

class UniformGrid {
 public:
  UniformGrid() = default;
  /// Cells of size `cell` covering `area` (at least one).
  UniformGrid(const Box2& area, double cell);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  double cellSize() const { return cell_; }
  int cellX(double x) const { return clampCell((x - area_.min.x()) / cell_, nx_); }
  int cellY(double y) const { return clampCell((y - area_.min.y()) / cell_, ny_); }
  int index(int i, int j) const { return j * nx_ + i; }
  int cellCount() const { return nx_ * ny_; }
  /// The cells' own area, without the border cells' reach beyond it.
  const Box2& area() const { return area_; }

  /// Bulk load: id k gets boxes[k]; invalid boxes are skipped. Replaces the contents.
  void assign(const std::vector<Box2>& boxes);
  void insert(int id, const Box2& box);
  void erase(int id, const Box2& box);

  const int* begin(int cell) const { return pool_.data() + cells_[cell].start; }
  const int* end(int cell) const { return pool_.data() + cells_[cell].start + cells_[cell].size; }
  /// Calls f(i, j) for every cell the box overlaps (clamped).
  template <class F>
  void forCells(const Box2& box, F&& f) const {
    const int i0 = cellX(box.min.x()), i1 = cellX(box.max.x()), j0 = cellY(box.min.y()), j1 = cellY(box.max.y());
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) f(i, j);
  }
  /// Region of cell (i, j) that clamped boxes may reach: a border cell extends to everything inserted beyond
  /// the grid.
  Box2 cellReach(int i, int j) const;

 private:
  struct Cell {
    int start = 0, size = 0, cap = 0;
  };
  /// floor(f) clamped to [0, n - 1] (NaN to 0); truncation is floor once f is known to be positive.
  static int clampCell(double f, int n) { return !(f > 0.0) ? 0 : f >= n - 1 ? n - 1 : static_cast<int>(f); }
  void push(int c, int id);
  void compact();

  Box2 area_;
  Box2 reach_;  ///< the area and every box ever inserted
  double cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<Cell> cells_;
  std::vector<int> pool_;
  size_t unused_ = 0;  ///< pool entries left behind by cells that moved
};

}  // namespace depth_polygon_nav
