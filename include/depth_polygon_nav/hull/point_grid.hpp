// A cluster's distinct finite points bucketed on a uniform grid (counting sort by cell): the index behind the
// hulls' search for points on the convex hull's edges and the concave hull's search for its next vertex.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstdint>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/polygon/grid_layout.hpp"

namespace depth_polygon_nav {

class PointGrid {
 public:
  /// Non-finite points are dropped and duplicates merged. Cells are about twice the spacing the points would
  /// have spread evenly over their bounding box, at most about four per point.
  explicit PointGrid(const Points2& points);

  /// The distinct points, grouped by cell ("slots").
  const Points2& points() const { return points_; }
  size_t size() const { return points_.size(); }
  const GridLayout& layout() const { return layout_; }
  /// Whether the points' extent can be squared in double precision (about 1e154 m); the grid is one cell if not.
  bool finiteExtent() const { return finite_extent_; }
  /// Slots [begin(cell), end(cell)) lie in the cell.
  uint32_t begin(size_t cell) const { return start_[cell]; }
  uint32_t end(size_t cell) const { return start_[cell + 1]; }

  /// The convex hull counter-clockwise from CGAL's first vertex, with the points that lie exactly on its edges
  /// inserted in order (exact predicates), as slots. 1 or 2 slots when the points are all equal or collinear.
  std::vector<uint32_t> convexRing() const;

 private:
  /// The points that may be vertices of the convex hull: all but those found strictly inside the hull of the
  /// extreme points of the neighbouring columns or rows of cells.
  std::vector<CGAL::Epick::Point_2> hullCandidates() const;
  /// The slot holding exactly p (p must be one of the points).
  uint32_t slotOf(const Point2& p) const;

  Points2 points_;
  GridLayout layout_;
  bool finite_extent_ = true;
  std::vector<uint32_t> start_;  ///< per cell, first slot; one extra entry at the end
};

}  // namespace depth_polygon_nav
