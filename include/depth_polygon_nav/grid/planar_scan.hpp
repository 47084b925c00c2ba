// A planar range scan without ROS (the fields of sensor_msgs/LaserScan the grids need) and the pose of its
// scan plane in the world's x-y plane.
#pragma once

#include <cmath>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

/// Beam i looks at angle_min + i * angle_increment in the sensor frame. Ranges as REP-117: +inf no return,
/// -inf too close, NaN an erroneous reading; a reading >= range_max is also a no-return.
struct PlanarScan {
  double angle_min = 0.0;        ///< rad
  double angle_increment = 0.0;  ///< rad; negative for a clockwise scanner
  double range_min = 0.0;        ///< m
  double range_max = 0.0;        ///< m
  std::vector<float> ranges;     ///< m

  double angle(size_t i) const { return angle_min + static_cast<double>(i) * angle_increment; }
  /// Throws InputError naming the field when the geometry is not finite or range_max <= range_min.
  void validate() const;
};

/// The sensor frame projected on the floor: its origin, the world bearing of its x axis, and whether it is
/// mounted upside down (its z axis points down, so sensor angles turn clockwise in the world).
struct ScanPose {
  Point2 origin{0, 0};
  double yaw = 0.0;
  bool upside_down = false;

  /// World bearing of sensor angle a.
  double bearing(double a) const { return upside_down ? yaw - a : yaw + a; }
};

/// The scan's returns in the world: beams with a range in [range_min, range_max), placed along their bearing
/// from the sensor's origin. No return, too close and erroneous readings give no point.
Points2 scanHits(const PlanarScan& scan, const ScanPose& pose);

}  // namespace depth_polygon_nav
