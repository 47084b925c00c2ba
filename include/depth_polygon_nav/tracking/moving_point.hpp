// What the obstacle tracker hands on: an obstacle point that moves, and how fast. The motion prediction
// (avoidance/motion_prediction.hpp) carries such points on to where they will be.
#pragma once

#include <limits>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

struct MovingPoint {
  Point2 position;
  Point2 velocity;                                              ///< m/s
  double turn_after = std::numeric_limits<double>::infinity();  ///< m walked before turning back (turnDistance)
};
using MovingPoints = std::vector<MovingPoint, Eigen::aligned_allocator<MovingPoint>>;

}  // namespace depth_polygon_nav
