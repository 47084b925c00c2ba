// A planar laser range finder: beams in the horizontal plane at the laser's height, so it only sees solids
// that cross that plane (a table top above it or a low box below it are invisible). All materials reflect.
#pragma once

#include <random>
#include <vector>

#include "depth_polygon_nav/sim/scene.hpp"

namespace depth_polygon_nav::sim {

struct LaserParams {
  double angle_min = -3.14159265358979323846 / 2;  ///< rad, relative to the laser's x axis
  double angle_max = 3.14159265358979323846 / 2;
  double angle_increment = 0.5 * 3.14159265358979323846 / 180;
  double range_min = 0.02;    ///< m
  double range_max = 8.0;     ///< m; farther beams report +inf (REP-117)
  double range_sigma = 0.01;  ///< m, Gaussian
  void validate() const;      ///< throws InputError
  int beams() const;
};

class LaserScanner {
 public:
  explicit LaserScanner(const LaserParams& params = {});

  /// Ranges from a laser at world position `origin` (x, y), heading `yaw` and height `z` above the floor.
  /// Beam i looks at yaw + angle_min + i * angle_increment. rng == nullptr: no noise.
  std::vector<float> scan(const Shapes& shapes, const Point2& origin, double yaw, double z,
                          std::mt19937* rng = nullptr) const;

  const LaserParams& params() const { return params_; }

 private:
  LaserParams params_;
};

/// Distance along the horizontal ray o + t (cos a, sin a) to the footprint of a shape, or +inf.
double rayToFootprint(const Shape& s, const Point2& o, const Point2& dir);

}  // namespace depth_polygon_nav::sim
