// A laser scan read one way (grid/planar_scan.hpp) for every stage: its returns as points (the avoidance's
// obstacles) and the free space its beams crossed (the world model's), from the same ScanPose.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "depth_polygon_nav/grid/planar_scan.hpp"
#include "depth_polygon_nav/world/world_model.hpp"

using namespace depth_polygon_nav;

namespace {

TEST(ScanHits, ReturnsInRangeAlongTheirBearing) {
  PlanarScan scan;
  scan.angle_min = -M_PI / 2;
  scan.angle_increment = M_PI / 2;
  scan.range_min = 0.1;
  scan.range_max = 4.0;
  const float inf = std::numeric_limits<float>::infinity();
  scan.ranges = {1.0f, 2.0f, 4.0f};  // the last one at range_max: no return
  ScanPose pose;
  pose.origin = Point2(1, 1);
  pose.yaw = M_PI / 2;  // looking along +y
  Points2 hits = scanHits(scan, pose);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].x(), 2.0, 1e-9);  // -90 deg of +y is +x
  EXPECT_NEAR(hits[0].y(), 1.0, 1e-9);
  EXPECT_NEAR(hits[1].x(), 1.0, 1e-9);
  EXPECT_NEAR(hits[1].y(), 3.0, 1e-9);
  // Upside down the angles turn clockwise; inf, -inf, NaN and too close give nothing.
  pose.upside_down = true;
  hits = scanHits(scan, pose);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].x(), 0.0, 1e-9);
  EXPECT_NEAR(hits[0].y(), 1.0, 1e-9);
  scan.ranges = {inf, -inf, std::numeric_limits<float>::quiet_NaN()};
  EXPECT_TRUE(scanHits(scan, pose).empty());
  scan.ranges = {0.05f, 0.1f, 3.99f};
  EXPECT_EQ(scanHits(scan, pose).size(), 2u);
}

TEST(ScanReading, AnUpsideDownLaserFreesTheMirroredSide) {
  PlanarScan scan;
  scan.angle_min = 0.2;
  scan.angle_increment = 0.1;
  scan.range_min = 0.1;
  scan.range_max = 5.0;
  scan.ranges.assign(5, 2.0f);  // beams at 0.2 .. 0.6 rad in the sensor frame
  ScanPose pose;
  pose.origin = Point2(0.5, 0);
  const ViewFootprint up = laserFreeSpace(scan, pose, 0.05);
  EXPECT_NO_THROW(checkFootprint(up));
  ASSERT_EQ(up.bearings.size(), 5u);
  EXPECT_NEAR(up.bearings.front(), 0.2, 1e-9);
  pose.upside_down = true;  // the same beams sweep -0.2 .. -0.6 rad in the world
  const ViewFootprint down = laserFreeSpace(scan, pose, 0.05);
  EXPECT_NO_THROW(checkFootprint(down));
  EXPECT_NEAR(down.bearings.front(), -0.6, 1e-9);
  EXPECT_NEAR(down.bearings.back(), -0.2, 1e-9);
  EXPECT_EQ(down.apex, Point2(0.5, 0));
  EXPECT_NEAR(down.far[0], 1.95, 1e-6);
}

}  // namespace
