// One point per grid cell: a depth frame gives ~100k points, the blocking check and the tracker need no more than
// one per few centimetres. The point kept is a real one (the first of its cell), not the cell's centre, so the
// check stays exact for the points it sees; what it drops lies within one cell of a point it keeps.
#pragma once

#include <cstdint>
#include <vector>

#include "depth_polygon_nav/common/cell_key.hpp"
#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

class PointThinning {
 public:
  /// cell > 0 and finite (m); throws ParameterError otherwise.
  explicit PointThinning(double cell);

  /// The first finite point of every occupied cell, in input order. The table is kept between calls (a stream
  /// of frames of one size allocates nothing for it) and shrinks after a frame four times the size of this one.
  Points2 thin(const Points2& points);
  /// The indices of the points thin() keeps, in input order.
  std::vector<size_t> keep(const Points2& points);

 private:
  double inv_cell_;
  std::vector<uint64_t> table_;  ///< open addressing, 0 = empty; keys are cell indices packed + 1
};

}  // namespace depth_polygon_nav
