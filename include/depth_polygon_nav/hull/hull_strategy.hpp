// Hull strategy (thesis 3.1.5): one simple polygon around the points of one cluster.
#pragma once

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/common/strategy.hpp"

namespace depth_polygon_nav {

class HullStrategy : public Strategy {
 public:
  /// A simple polygon, counter-clockwise, vertices taken from `points`. Fewer than 3 distinct points or
  /// collinear input give a degenerate polygon (1 or 2 vertices) that downstream stages treat as a point or
  /// a segment obstacle.
  virtual Polygon hull(const Points2& points) const = 0;

 protected:
  HullStrategy() = default;
};

}  // namespace depth_polygon_nav
