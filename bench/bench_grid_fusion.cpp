// Grid fusion at the size the robot runs it (10 m x 10 m at 5 cm, 40,000 cells): the laser grid update of
// one 361-beam scan, the Kinect grid update of one frame's obstacle points and view footprint, the fusion
// rule and the virtual scan; and, side by side, the chain one writes without a grid library: laser_geometry's
// projection to a cloud, then marching each beam through a plain grid in half-cell steps (the update), and
// marching the virtual beams the same way (the scan).
#include <benchmark/benchmark.h>
#include <laser_geometry/laser_geometry.h>
#include <sensor_msgs/point_cloud2_iterator.h>

#include <cmath>
#include <random>

#include "depth_polygon_nav/grid/grid_fusion.hpp"
#include "depth_polygon_nav/ros/grid_conversions.hpp"

using namespace depth_polygon_nav;

namespace {

/// A 361-beam half-circle scan in a 5 m x 4 m room with a few boxes; a tenth of the beams see nothing.
sensor_msgs::LaserScan roomScan() {
  sensor_msgs::LaserScan s;
  s.header.frame_id = "laser";
  s.angle_min = -M_PI / 2;
  s.angle_max = M_PI / 2;
  s.angle_increment = M_PI / 360;
  s.range_min = 0.02f;
  s.range_max = 8.0f;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i <= 360; ++i) {
    const double a = s.angle_min + i * s.angle_increment;
    const double c = std::cos(a), sn = std::sin(a);
    double r = c > 1e-9 ? 4.0 / c : 1e9;                           // end wall 4 m ahead
    if (std::abs(sn) > 1e-9) r = std::min(r, 2.0 / std::abs(sn));  // side walls 2 m left and right
    if (u(rng) < 0.15) r = 1.0 + 2.0 * u(rng);                     // clutter
    s.ranges.push_back(u(rng) < 0.1 ? std::numeric_limits<float>::infinity() : static_cast<float>(r));
  }
  return s;
}

/// One Kinect frame's in-band points (a table top and a box face, 2 cm apart as a 640x480 frame gives them
/// at 2 m) and the view wedge it observed.
struct KinectFrame {
  Points2 points;
  ViewFootprint footprint;
};
const KinectFrame& kinectFrame() {
  static const KinectFrame f = [] {
    KinectFrame k;
    for (double x = 2.0; x < 3.2; x += 0.01)
      for (double y = -0.2; y < 0.6; y += 0.01) k.points.emplace_back(x, y);  // table top: 9,600
    for (double y = -1.2; y < -0.6; y += 0.004)
      for (int z = 0; z < 40; ++z) k.points.emplace_back(1.6, y);  // box face: many pixels per cell
    k.footprint.apex = Point2(0.156, 0.0);
    for (int i = 0; i < 64; ++i) {
      k.footprint.bearings.push_back(-0.5 + i / 63.0);
      k.footprint.near.push_back(1.0);
      k.footprint.far.push_back(3.5);
    }
    return k;
  }();
  return f;
}

const ScanPose kLaser{Point2(0.12, 0.0), 0.0};

void FusedUpdateAndVirtualScan10m(benchmark::State& state) {
  GridFusion fusion;
  const PlanarScan scan = ros_conv::fromMsg(roomScan());
  const KinectFrame& k = kinectFrame();
  PlanarScan virt = VirtualScanParams().geometryFor(scan);
  for (auto _ : state) {
    fusion.addKinect(k.points, k.footprint);
    fusion.addScan(scan, kLaser);
    fusion.fuse();
    fusion.virtualScan(kLaser, virt);
    benchmark::DoNotOptimize(virt.ranges.data());
  }
  state.counters["points"] = static_cast<double>(k.points.size());
}
BENCHMARK(FusedUpdateAndVirtualScan10m)->Name("FusedUpdateAndVirtualScan10m__ours")->Unit(benchmark::kMicrosecond);

void LaserUpdate10m(benchmark::State& state) {
  GridFusion fusion;
  const sensor_msgs::LaserScan msg = roomScan();
  for (auto _ : state) {
    fusion.addScan(ros_conv::fromMsg(msg), kLaser);  // the message conversion is part of the online cost
    benchmark::ClobberMemory();
  }
}
BENCHMARK(LaserUpdate10m)->Name("LaserUpdate10m__ours")->Unit(benchmark::kMicrosecond);

void VirtualScan10m(benchmark::State& state) {
  GridFusion fusion;
  const PlanarScan scan = ros_conv::fromMsg(roomScan());
  fusion.addScan(scan, kLaser);
  fusion.fuse();
  PlanarScan virt = VirtualScanParams().geometryFor(scan);
  for (auto _ : state) {
    fusion.virtualScan(kLaser, virt);
    benchmark::DoNotOptimize(virt.ranges.data());
  }
}
BENCHMARK(VirtualScan10m)->Name("VirtualScan10m__ours")->Unit(benchmark::kMicrosecond);

// ---- the anchor: laser_geometry + a plain grid marched in half-cell steps --------------------------------

struct NaiveGrid {
  double res = 0.05, ox = -5.0, oy = -5.0;
  int w = 200, h = 200;
  std::vector<float> log_odds = std::vector<float>(200 * 200, 0.0f);
  int index(double x, double y) const {
    const int i = static_cast<int>(std::floor((x - ox) / res)), j = static_cast<int>(std::floor((y - oy) / res));
    return i < 0 || j < 0 || i >= w || j >= h ? -1 : j * w + i;
  }
};

void naiveUpdate(NaiveGrid& g, const sensor_msgs::PointCloud2& cloud, const Point2& o) {
  const float hit = std::log(0.7f / 0.3f), miss = std::log(0.4f / 0.6f);
  sensor_msgs::PointCloud2ConstIterator<float> x(cloud, "x"), y(cloud, "y");
  for (; x != x.end(); ++x, ++y) {
    const Point2 p = o + Point2(*x, *y);
    const double len = (p - o).norm();
    const Point2 d = (p - o) / len;
    for (double t = 0; t < len - g.res; t += 0.5 * g.res) {
      const int i = g.index(o.x() + t * d.x(), o.y() + t * d.y());
      if (i >= 0) g.log_odds[i] = std::max(-2.0f, g.log_odds[i] + miss);
    }
    const int i = g.index(p.x(), p.y());
    if (i >= 0) g.log_odds[i] = std::min(3.5f, g.log_odds[i] + hit);
  }
}

void LaserUpdate10mNaive(benchmark::State& state) {
  laser_geometry::LaserProjection projection;
  NaiveGrid grid;
  const sensor_msgs::LaserScan msg = roomScan();
  sensor_msgs::PointCloud2 cloud;
  for (auto _ : state) {
    projection.projectLaser(msg, cloud, -1.0);  // drops the no-returns: nothing clears along them
    naiveUpdate(grid, cloud, kLaser.origin);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(LaserUpdate10mNaive)->Name("LaserUpdate10m__laser_geometry_naive")->Unit(benchmark::kMicrosecond);

void VirtualScan10mNaive(benchmark::State& state) {
  laser_geometry::LaserProjection projection;
  NaiveGrid grid;
  const sensor_msgs::LaserScan msg = roomScan();
  sensor_msgs::PointCloud2 cloud;
  projection.projectLaser(msg, cloud, -1.0);
  naiveUpdate(grid, cloud, kLaser.origin);
  std::vector<float> ranges(msg.ranges.size());
  const float occupied = std::log(0.6f / 0.4f);
  for (auto _ : state) {
    for (size_t b = 0; b < ranges.size(); ++b) {
      const double a = msg.angle_min + b * msg.angle_increment;
      const Point2 d(std::cos(a), std::sin(a));
      ranges[b] = std::numeric_limits<float>::infinity();
      for (double t = msg.range_min; t <= msg.range_max; t += 0.5 * grid.res) {
        const int i = grid.index(kLaser.origin.x() + t * d.x(), kLaser.origin.y() + t * d.y());
        if (i < 0) break;
        if (grid.log_odds[i] > occupied) {
          ranges[b] = static_cast<float>(t);
          break;
        }
      }
    }
    benchmark::DoNotOptimize(ranges.data());
  }
}
BENCHMARK(VirtualScan10mNaive)->Name("VirtualScan10m__naive_march")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
