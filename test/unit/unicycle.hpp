// The simulated differential-drive robot of the avoidance tests.
#pragma once

#include <cmath>

#include "depth_polygon_nav/avoidance/path_follower.hpp"

namespace depth_polygon_nav {

/// Exact unicycle step over dt.
inline void drive(PlanarPose& p, const VelocityCommand& c, double dt) {
  if (std::abs(c.angular) < 1e-9) {
    p.position += c.linear * dt * Point2(std::cos(p.yaw), std::sin(p.yaw));
  } else {
    const double r = c.linear / c.angular, y1 = p.yaw + c.angular * dt;
    p.position += r * Point2(std::sin(y1) - std::sin(p.yaw), std::cos(p.yaw) - std::cos(y1));
    p.yaw = y1;
  }
}

}  // namespace depth_polygon_nav
