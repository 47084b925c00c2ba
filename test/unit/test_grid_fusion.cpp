// Grid fusion (thesis 5.2, tables 5.3/5.4): the laser grid's ray casting, the Kinect grid's footprint
// clearing, the fusion rule, and the virtual scan against ranges computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/grid/grid_fusion.hpp"

using namespace depth_polygon_nav;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// A laser at `pose` facing a wall x = wall_x (world), 181 beams over +-60 degrees.
PlanarScan wallScan(const ScanPose& pose, double wall_x, double range_max = 8.0) {
  PlanarScan s;
  s.angle_min = -M_PI / 3;
  s.angle_increment = M_PI / 3 / 90;
  s.range_min = 0.05;
  s.range_max = range_max;
  for (int i = 0; i <= 180; ++i) {
    const double b = pose.bearing(s.angle(i));
    const double r = std::cos(b) > 1e-6 ? (wall_x - pose.origin.x()) / std::cos(b) : kInf;
    s.ranges.push_back(r < range_max ? static_cast<float>(r) : kInf);
  }
  return s;
}

PlanarScan geometryOf(const PlanarScan& s) {
  PlanarScan g = s;
  std::fill(g.ranges.begin(), g.ranges.end(), 0.0f);
  return g;
}

/// A view wedge from `apex` looking along +x, +-half_fov, observed between near and far.
ViewFootprint wedge(const Point2& apex, double half_fov, double near, double far, int columns = 33) {
  ViewFootprint f;
  f.apex = apex;
  for (int i = 0; i < columns; ++i) {
    f.bearings.push_back(-half_fov + 2 * half_fov * i / (columns - 1));
    f.near.push_back(near);
    f.far.push_back(far);
  }
  return f;
}

/// Points filling the rectangle [x0, x1] x [y0, y1] every `step`.
Points2 filledRect(double x0, double x1, double y0, double y1, double step = 0.02) {
  Points2 pts;
  for (double x = x0; x <= x1; x += step)
    for (double y = y0; y <= y1; y += step) pts.emplace_back(x, y);
  return pts;
}

CellState stateAt(const OccupancyGrid2D& g, const Point2& p) { return g.state(g.window().cellOf(p)); }
CellState fusedAt(const GridFusion& f, const Point2& p) {
  return static_cast<CellState>(f.fused()[f.fusedWindow().index(f.fusedWindow().cellOf(p))]);
}

}  // namespace

TEST(GridFusionParams, RejectsBadValuesByName) {
  GridFusionParams p;
  p.resolution = 0;
  EXPECT_THROW(GridFusion{p}, ParameterError);
  p = {};
  p.recentre_distance = 6.0;
  EXPECT_THROW(GridFusion{p}, ParameterError);
  p = {};
  p.laser.p_hit = 0.3;
  try {
    GridFusion f(p);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("laser/p_hit"), std::string::npos) << e.what();
  }
  p = {};
  p.kinect.p_free = 0.7;
  try {
    GridFusion f(p);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("kinect/p_free"), std::string::npos) << e.what();
  }
}

TEST(GridFusionParams, ReadFromParameterKeys) {
  const MapParameterSource src({{"size_x", "6"},
                                {"resolution", "0.1"},
                                {"laser/p_hit", "0.8"},
                                {"kinect/p_free", "0.3"},
                                {"unknown_is_obstacle", "true"}});
  const GridFusionParams p = GridFusionParams::from(src);
  EXPECT_EQ(p.size_x, 6.0);
  EXPECT_EQ(p.size_y, 10.0);
  EXPECT_EQ(p.laser.p_hit, 0.8);
  EXPECT_EQ(p.kinect.p_hit, 0.7);
  EXPECT_EQ(p.kinect.p_free, 0.3);
  EXPECT_TRUE(p.unknown_is_obstacle);
  EXPECT_EQ(p.window().width, 60);
  EXPECT_EQ(p.window().height, 100);
  const MapParameterSource bad(std::map<std::string, std::string>{{"size_x", "ten"}});
  EXPECT_THROW(GridFusionParams::from(bad), ParameterError);
}

TEST(VirtualScanParams, TheLaserGeometryUnlessSetOtherwise) {
  PlanarScan laser;
  laser.angle_min = -1.0;
  laser.angle_increment = 0.01;
  laser.range_min = 0.02;
  laser.range_max = 8.0;
  laser.ranges.assign(201, 1.0f);
  const PlanarScan same = VirtualScanParams().geometryFor(laser);
  EXPECT_EQ(same.angle_min, -1.0);
  EXPECT_EQ(same.angle_increment, 0.01);
  EXPECT_EQ(same.range_max, 8.0);
  EXPECT_EQ(same.ranges.size(), 201u);
  VirtualScanParams v = VirtualScanParams::from(MapParameterSource(
      {{"virtual_scan/angle_min", "-0.5"}, {"virtual_scan/angle_max", "0.5"}, {"virtual_scan/range_max", "4"}}));
  const PlanarScan narrow = v.geometryFor(laser);
  EXPECT_EQ(narrow.angle_min, -0.5);
  EXPECT_EQ(narrow.ranges.size(), 101u);
  EXPECT_EQ(narrow.range_max, 4.0);
  v.angle_max = -0.6;  // before angle_min
  EXPECT_THROW(v.geometryFor(laser), InputError);
  v = {};
  v.range_max = 0.01;  // below range_min
  EXPECT_THROW(v.geometryFor(laser), InputError);
}

TEST(VirtualScanParams, RefusesBadValuesByName) {
  auto refused = [](std::map<std::string, std::string> values, const std::string& name) {
    try {
      VirtualScanParams::from(MapParameterSource(std::move(values)));
    } catch (const ParameterError& e) {
      return std::string(e.what()).find(name) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused({{"virtual_scan/angle_increment", "0"}}, "virtual_scan/angle_increment"));
  EXPECT_TRUE(refused({{"virtual_scan/range_max", "-1"}}, "virtual_scan/range_max"));
  EXPECT_TRUE(refused({{"virtual_scan/range_min", "3"}, {"virtual_scan/range_max", "2"}}, "virtual_scan/range_min"));
  EXPECT_TRUE(refused({{"virtual_scan/angle_min", "1"}, {"virtual_scan/angle_max", "0"}}, "virtual_scan/angle_max"));
  using Values = std::map<std::string, std::string>;
  EXPECT_NO_THROW(VirtualScanParams::from(MapParameterSource(Values{{"virtual_scan/range_max", "4"}})));
  EXPECT_THROW(GridFusionParams::from(MapParameterSource(Values{{"size_y", "0"}})), ParameterError);
}

TEST(LaserGrid, FreeAlongTheBeamOccupiedAtTheHitUnknownBehind) {
  GridFusion f;
  const ScanPose pose{Point2(0.3, -0.2), 0.0};
  const auto counts = f.addScan(wallScan(pose, 2.02), pose);
  EXPECT_EQ(counts.beams, 181u);
  EXPECT_EQ(counts.hits, 181u);
  const OccupancyGrid2D& g = f.laserGrid();
  EXPECT_EQ(stateAt(g, Point2(1.0, -0.2)), kCellFree);
  EXPECT_EQ(stateAt(g, Point2(1.95, 0.5)), kCellFree);
  EXPECT_EQ(stateAt(g, Point2(2.02, -0.2)), kCellOccupied);
  EXPECT_EQ(stateAt(g, Point2(2.02, 1.5)), kCellOccupied);
  EXPECT_EQ(stateAt(g, Point2(2.5, -0.2)), kCellUnknown);   // behind the wall
  EXPECT_EQ(stateAt(g, Point2(-1.0, -0.2)), kCellUnknown);  // behind the laser
  // Neighbouring beams graze the wall's cells but never clear a cell this scan hit: the wall is whole.
  for (double y = -1.7; y <= 1.3; y += 0.05) EXPECT_EQ(stateAt(g, Point2(2.02, y)), kCellOccupied) << y;
}

TEST(LaserGrid, NoReturnsClearOnlyAndBadReadingsAreSkipped) {
  GridFusionParams p;
  p.laser_max_range = 3.0;
  GridFusion f(p);
  const ScanPose pose{Point2(0, 0), M_PI / 2};  // looking along +y
  PlanarScan s;
  s.angle_min = -0.01;
  s.angle_increment = 0.01;
  s.range_min = 0.1;
  s.range_max = 8.0;
  s.ranges = {kInf, 8.0f, 5.0f, std::numeric_limits<float>::quiet_NaN(), 0.05f, -kInf};
  const auto counts = f.addScan(s, pose);
  EXPECT_EQ(counts.hits, 0u);  // 5 m is beyond laser_max_range: clears only
  EXPECT_EQ(counts.clear_only, 3u);
  EXPECT_EQ(counts.skipped, 3u);
  EXPECT_EQ(stateAt(f.laserGrid(), Point2(0.0, 2.9)), kCellFree);
  EXPECT_EQ(stateAt(f.laserGrid(), Point2(0.0, 3.2)), kCellUnknown);
  // Within the cap, a 2 m reading marks its end.
  GridFusion fresh(p);
  s.ranges = {2.0f};
  s.angle_min = 0.0;
  EXPECT_EQ(fresh.addScan(s, pose).hits, 1u);
  EXPECT_EQ(stateAt(fresh.laserGrid(), Point2(0.0, 2.01)), kCellOccupied);
  s.angle_increment = 0.0;
  EXPECT_THROW(fresh.addScan(s, pose), InputError);
}

TEST(LaserGrid, AnUpsideDownLaserMirrorsItsAngles) {
  GridFusion f;
  PlanarScan s;
  s.angle_min = 0.5;
  s.angle_increment = 0.1;
  s.range_min = 0.1;
  s.range_max = 8.0;
  s.ranges = {1.0f};
  f.addScan(s, ScanPose{Point2(0, 0), 0.0, true});
  EXPECT_EQ(stateAt(f.laserGrid(), Point2(std::cos(-0.5) * 1.01, std::sin(-0.5) * 1.01)), kCellOccupied);
}

TEST(KinectGrid, PointsOccupyFootprintClearsAndForgetsWhatIsGone) {
  GridFusion f;
  const ViewFootprint view = wedge(Point2(0, 0), 0.5, 0.5, 3.0);
  const Points2 table = filledRect(1.5, 1.8, -0.3, 0.3);
  const auto counts = f.addKinect(table, view);
  EXPECT_EQ(counts.points, table.size());
  EXPECT_EQ(counts.outside, 0u);
  EXPECT_GE(counts.occupied_cells, 6u * 12u);
  EXPECT_GT(counts.cleared_cells, 1000u);
  const OccupancyGrid2D& g = f.kinectGrid();
  EXPECT_EQ(stateAt(g, Point2(1.6, 0.0)), kCellOccupied);
  EXPECT_EQ(stateAt(g, Point2(1.0, 0.0)), kCellFree);
  EXPECT_EQ(stateAt(g, Point2(2.5, 0.5)), kCellFree);
  EXPECT_EQ(stateAt(g, Point2(0.3, 0.0)), kCellUnknown);  // nearer than the view reaches
  EXPECT_EQ(stateAt(g, Point2(1.0, 1.5)), kCellUnknown);  // outside the field of view
  // The table is taken away: frames that see the place free clear it (three misses outweigh a hit).
  for (int i = 0; i < 3; ++i) f.addKinect({}, view);
  EXPECT_EQ(stateAt(g, Point2(1.6, 0.0)), kCellFree);
  // What the camera does not see now is remembered.
  f.addKinect(filledRect(1.5, 1.8, -0.3, 0.3), view);
  f.addKinect({}, wedge(Point2(0, 0), 0.2, 0.5, 1.4));
  EXPECT_EQ(stateAt(g, Point2(1.6, 0.0)), kCellOccupied);
  // Points outside the window are counted and dropped; NaN points are ignored.
  const auto far = f.addKinect({Point2(50, 0), Point2(std::nan(""), 0)}, ViewFootprint{});
  EXPECT_EQ(far.points, 1u);
  EXPECT_EQ(far.outside, 1u);
}

TEST(Fusion, KinectObstacleWinsOtherwiseTheLaserCell) {
  GridFusion f;
  const ScanPose pose{Point2(0, 0), 0.0};
  f.addScan(wallScan(pose, 3.02), pose);                                             // laser: free to x = 3, wall at 3
  f.addKinect(filledRect(1.5, 1.8, -0.3, 0.3), wedge(Point2(0, 0), 0.5, 0.5, 4.0));  // Kinect: the table
  f.fuse();
  EXPECT_EQ(fusedAt(f, Point2(1.6, 0.0)), kCellOccupied);  // Kinect occupied, laser free
  EXPECT_EQ(stateAt(f.laserGrid(), Point2(1.6, 0.0)), kCellFree);
  EXPECT_EQ(fusedAt(f, Point2(3.02, 0.0)), kCellOccupied);  // Kinect free (within its view), laser occupied
  EXPECT_EQ(stateAt(f.kinectGrid(), Point2(3.02, 0.0)), kCellFree);
  EXPECT_EQ(fusedAt(f, Point2(1.0, 0.0)), kCellFree);     // both free
  EXPECT_EQ(fusedAt(f, Point2(3.5, 0.0)), kCellUnknown);  // Kinect free, laser unknown: the laser's
  EXPECT_EQ(stateAt(f.kinectGrid(), Point2(3.5, 0.0)), kCellFree);
  EXPECT_EQ(stateAt(f.kinectGrid(), Point2(1.0, -1.2)), kCellUnknown);
  EXPECT_EQ(fusedAt(f, Point2(1.0, -1.2)), kCellFree);  // Kinect unknown, laser free
}

TEST(VirtualScan, ReproducesTheLaserWallAndAddsTheKinectTable) {
  GridFusion f;
  const ScanPose pose{Point2(0.12, 0.0), 0.0};
  const double wall = 3.02;
  const PlanarScan real = wallScan(pose, wall);
  f.addScan(real, pose);
  f.fuse();
  PlanarScan virt = geometryOf(real);
  f.virtualScan(pose, virt);
  // A beam enters the wall's column of cells at x = 3.0 and meets the cell holding its real hit at the latest.
  auto expectWall = [&](size_t i) {
    const double b = pose.bearing(real.angle(i));
    if (std::abs(std::tan(b) * (wall - pose.origin.x())) > 4.5) return;  // the hit lies outside the window
    EXPECT_GE(virt.ranges[i], (3.0 - pose.origin.x()) / std::cos(b) - 1e-4) << "beam " << i;
    EXPECT_LE(virt.ranges[i], real.ranges[i] + 1e-4) << "beam " << i;
  };
  size_t exact = 0;
  for (size_t i = 0; i < real.ranges.size(); ++i) {
    expectWall(i);
    if (std::isinf(virt.ranges[i])) {
      EXPECT_GT(real.ranges[i], 5.0) << "beam " << i;  // left the window
    }
    exact += std::abs(virt.ranges[i] - (3.0 - pose.origin.x()) / std::cos(pose.bearing(real.angle(i)))) < 1e-4;
  }
  EXPECT_GT(exact, real.ranges.size() * 3 / 4);  // most beams cross x = 3.0 inside the cell of their hit
  // Now the Kinect sees a table top at x in [1.5, 1.8], y in [-0.3, 0.3] that the laser passes under.
  f.addKinect(filledRect(1.51, 1.8, -0.29, 0.29), wedge(Point2(0.15, 0), 0.5, 0.5, 3.0));
  f.addScan(real, pose);
  f.fuse();
  f.virtualScan(pose, virt);
  size_t on_table = 0;
  for (size_t i = 0; i < real.ranges.size(); ++i) {
    const double b = pose.bearing(real.angle(i));
    const double y_at_table = pose.origin.y() + std::tan(b) * (1.5 - pose.origin.x());
    if (std::abs(y_at_table) < 0.28) {
      ++on_table;
      EXPECT_NEAR(virt.ranges[i], (1.5 - pose.origin.x()) / std::cos(b), 1e-4) << "beam " << i;
    } else if (std::abs(y_at_table) > 0.36 &&
               std::abs(pose.origin.y() + std::tan(b) * (1.85 - pose.origin.x())) > 0.36) {
      expectWall(i);
    }
  }
  EXPECT_GT(on_table, 20u);
}

TEST(VirtualScan, NoReturnBeyondRangeMaxAndUnknownAsObstacleOption) {
  GridFusionParams p;
  GridFusion f(p);
  const ScanPose pose{Point2(0, 0), 0.0};
  f.addScan(wallScan(pose, 3.02), pose);
  f.fuse();
  PlanarScan virt = geometryOf(wallScan(pose, 3.02));
  virt.range_max = 2.5;
  f.virtualScan(pose, virt);
  for (float r : virt.ranges) EXPECT_TRUE(std::isinf(r) && r > 0);
  // Looking backwards into cells never observed: free by default, an obstacle when asked.
  PlanarScan back = geometryOf(wallScan(pose, 3.02));
  f.virtualScan(ScanPose{Point2(0, 0), M_PI}, back);
  for (float r : back.ranges) EXPECT_TRUE(std::isinf(r));
  p.unknown_is_obstacle = true;
  GridFusion cautious(p);
  cautious.addScan(wallScan(pose, 3.02), pose);
  cautious.fuse();
  cautious.virtualScan(ScanPose{Point2(0, 0), M_PI}, back);
  for (float r : back.ranges) EXPECT_LT(r, 0.2f);
}

TEST(GridFusion, TheWindowFollowsTheRobotAndKeepsTheWorldInPlace) {
  GridFusion f;  // 10 m window, recentred beyond 1 m
  ScanPose pose{Point2(0, 0), 0.0};
  f.addScan(wallScan(pose, 3.02), pose);
  const Point2 c0 = f.window().centrePoint();
  pose.origin = Point2(0.8, 0.0);
  f.addScan(wallScan(pose, 3.02), pose);
  EXPECT_NEAR((f.window().centrePoint() - c0).norm(), 0.0, 1e-12);  // within the hysteresis
  pose.origin = Point2(2.5, 0.3);
  f.addScan(wallScan(pose, 3.02), pose);
  EXPECT_LT((f.window().centrePoint() - pose.origin).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_EQ(stateAt(f.laserGrid(), Point2(3.02, 1.0)), kCellOccupied);
  EXPECT_EQ(stateAt(f.laserGrid(), Point2(1.0, 0.0)), kCellFree);  // seen from the first poses
}
