// The planar laser sees only solids that cross its plane, at the right ranges, whatever their material.
#include <gtest/gtest.h>

#include <cmath>

#include "depth_polygon_nav/sim/laser_scanner.hpp"

using namespace depth_polygon_nav;
using namespace depth_polygon_nav::sim;

namespace {
int beamAt(const LaserParams& p, double angle) {
  return static_cast<int>(std::lround((angle - p.angle_min) / p.angle_increment));
}
double beamAngle(const LaserParams& p, int beam) { return p.angle_min + beam * p.angle_increment; }
}  // namespace

TEST(SimLaser, DefaultIs180DegreesAtHalfDegree) {
  LaserParams p;
  EXPECT_EQ(p.beams(), 361);
}

TEST(SimLaser, WallRangesFollowTheSecant) {
  LaserScanner laser;
  Shapes s{Shape::box({3.05, 0}, 0.1, 40, 0, 2)};
  const auto r = laser.scan(s, {0, 0}, 0.0, 0.3);
  for (double a : {-1.1, -0.6, 0.0, 0.3, 1.0}) {
    const int i = beamAt(laser.params(), a);
    EXPECT_NEAR(r[i], 3.0 / std::cos(beamAngle(laser.params(), i)), 1e-4);
  }
  // Beyond range_max (8 m): no return, +inf.
  EXPECT_TRUE(std::isinf(r[beamAt(laser.params(), -1.3)]) && r[beamAt(laser.params(), -1.3)] > 0);
}

TEST(SimLaser, SeesOnlyItsPlane) {
  LaserScanner laser;
  const double h = 0.3;
  // Ahead at 2 m: a table top (0.71-0.75 m), a low box (0-0.2 m), a hanging coat (0.55-1.65 m): all missed.
  // To the left at 1.5 m: a box crossing the plane, dark (IR-absorbing): the laser still sees it.
  Shapes s{Shape::box({2.0, 0.0}, 0.6, 0.6, 0.71, 0.75), Shape::box({2.0, -0.8}, 0.4, 0.4, 0.0, 0.2),
           Shape::box({2.0, 0.8}, 0.3, 0.5, 0.55, 1.65), Shape::box({0.0, 1.7}, 0.4, 0.4, 0.0, 1.0)};
  s[3].material = Material::kDark;
  const auto r = laser.scan(s, {0, 0}, 0.0, h);
  int finite = 0;
  for (size_t i = 0; i < r.size(); ++i) {
    if (!std::isfinite(r[i])) continue;
    ++finite;
    const double a = laser.params().angle_min + i * laser.params().angle_increment;
    EXPECT_GT(a, 1.35) << "beam " << i << " at " << a << " hit something out of plane";
  }
  EXPECT_GT(finite, 5);
  EXPECT_NEAR(r[beamAt(laser.params(), M_PI / 2)], 1.5, 1e-4);
  // The same solids raised into the plane are seen.
  for (auto& sh : s) {
    sh.z_min = 0.0;
    sh.z_max = 1.0;
  }
  const auto r2 = laser.scan(s, {0, 0}, 0.0, h);
  EXPECT_NEAR(r2[beamAt(laser.params(), 0.0)], 1.7, 1e-4);
}

TEST(SimLaser, CylinderAndHeadingAndRangeLimits) {
  LaserParams p;
  p.range_max = 5.0;
  p.range_min = 0.1;
  LaserScanner laser(p);
  // Robot at (1, 1) heading +y; a cylinder 2 m ahead along +y, a wall 7 m to the right (out of range).
  Shapes s{Shape::cylinder({1, 3.0}, 0.25, 0, 1), Shape::box({8.0, 1.0}, 0.1, 10, 0, 2)};
  const auto r = laser.scan(s, {1, 1}, M_PI / 2, 0.3);
  EXPECT_NEAR(r[beamAt(p, 0.0)], 1.75, 1e-4);
  EXPECT_TRUE(std::isinf(r[beamAt(p, -M_PI / 2)]) && r[beamAt(p, -M_PI / 2)] > 0);
  // Too close to measure: -inf (REP-117).
  Shapes near{Shape::box({1.0, 1.08}, 1.0, 0.1, 0, 1)};
  const auto r3 = laser.scan(near, {1, 1}, M_PI / 2, 0.3);
  EXPECT_TRUE(std::isinf(r3[beamAt(p, 0.0)]) && r3[beamAt(p, 0.0)] < 0);
}

TEST(SimLaser, NoiseIsSeededAndSmall) {
  LaserScanner laser;
  Shapes s{Shape::box({3.05, 0}, 0.1, 40, 0, 2)};
  std::mt19937 a(5), b(5);
  const auto ra = laser.scan(s, {0, 0}, 0.0, 0.3, &a);
  const auto rb = laser.scan(s, {0, 0}, 0.0, 0.3, &b);
  EXPECT_EQ(ra, rb);
  double s2 = 0;
  int n = 0;
  for (size_t i = 100; i < 260; ++i) {
    const double a_i = laser.params().angle_min + i * laser.params().angle_increment;
    const double e = ra[i] - 3.0 / std::cos(a_i);
    s2 += e * e;
    ++n;
  }
  EXPECT_NEAR(std::sqrt(s2 / n), laser.params().range_sigma, 0.3 * laser.params().range_sigma);
}
