// Grid fusion offline over a simulated laser_blind bag (the path `dpn fuse` takes), checked against the
// simulator's ground truth: the virtual scan reports the table top and the low box the laser misses; and the
// dpn fuse command end to end, with its errors.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>

#include <boost/filesystem.hpp>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "depth_polygon_nav/sim/ground_truth.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/sim/sim_yaml.hpp"
#include "depth_polygon_nav/ros/fusion_bag.hpp"
#include "depth_polygon_nav/sim_ros/sim_bag.hpp"
#include "run_command.hpp"

using namespace depth_polygon_nav;
namespace fs = boost::filesystem;

namespace {

/// Distance along the ray to the boundary of a polygon, or +inf.
double rayToPolygon(const Point2& o, double bearing, const Points2& v) {
  const Point2 d(std::cos(bearing), std::sin(bearing));
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < v.size(); ++i) {
    const Point2 a = v[i], e = v[(i + 1) % v.size()] - a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Point2 w = a - o;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den, u = (w.x() * d.y() - w.y() * d.x()) / den;
    if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
  }
  return best;
}

class FusionBag : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("dpn_fusion_bag_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    scene_ = io::loadScene("../config/scenes/laser_blind.yaml");
    sim::SimulatorConfig config;
    config.seed = 7;
    ros_conv::writeSimulationBag(scene_, io::loadScript("../config/scripts/laser_blind_approach.yaml"), config,
                                 path("laser_blind.bag"));
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string path(const std::string& name) { return (dir_ / name).string(); }

  static fs::path dir_;
  static sim::Scene scene_;
};
fs::path FusionBag::dir_;
sim::Scene FusionBag::scene_;

}  // namespace

TEST_F(FusionBag, VirtualScanSeesWhatOnlyTheKinectSees) {
  GridFusion fusion;
  std::vector<ros_conv::FusedScan> scans;
  const auto summary =
      ros_conv::fuseBag(path("laser_blind.bag"), {}, fusion, [&](const ros_conv::FusedScan& s) { scans.push_back(s); });
  EXPECT_EQ(summary.scans, 100u);
  EXPECT_EQ(summary.dropped_scans, 0u);
  EXPECT_EQ(summary.depth_frames, 51u);
  EXPECT_EQ(summary.dropped_depth, 0u);
  EXPECT_EQ(summary.laser_frame, "laser");
  ASSERT_EQ(scans.size(), 100u);

  // The laser was placed from tf at each stamp: the robot drives at 0.15 m/s from x = 0 after 1 s.
  const ros_conv::FusedScan& last = scans.back();
  EXPECT_NEAR(last.laser.origin.x(), 0.12 + 0.6, 0.01);
  EXPECT_NEAR(last.laser.yaw, 0.0, 1e-6);

  const auto truth = sim::groundTruth(scene_, 0.0);
  std::set<std::string> laser_blind = {"table", "low_box", "wall_shelf", "wall_cabinet", "bench"};
  size_t blind = 0, matched = 0;
  std::set<std::string> seen;
  for (size_t i = 0; i < last.real.ranges.size(); ++i) {
    const double bearing = last.laser.bearing(last.real.angle(i));
    double gt = std::numeric_limits<double>::infinity();
    std::string name;
    for (const auto& f : truth) {
      const double t = rayToPolygon(last.laser.origin, bearing, f.polygon.vertices);
      if (t < gt) {
        gt = t;
        name = f.name;
      }
    }
    if (!laser_blind.count(name) || gt > 2.5 || last.real.ranges[i] < gt + 0.2) continue;
    ++blind;
    if (std::abs(last.virtual_scan.ranges[i] - gt) < 0.1) {
      ++matched;
      seen.insert(name);
    }
  }
  EXPECT_GT(blind, 40u);
  EXPECT_GT(matched, blind * 85 / 100) << matched << " of " << blind;
  EXPECT_EQ(seen, (std::set<std::string>{"table", "low_box"}));

  // Straight ahead: the table's front edge at x = 2.0, while the laser passes under it.
  const size_t ahead = static_cast<size_t>(std::lround(-last.real.angle_min / last.real.angle_increment));
  EXPECT_GT(last.real.ranges[ahead], 4.0);
  EXPECT_NEAR(last.virtual_scan.ranges[ahead], 2.0 - last.laser.origin.x(), 0.08);
}

TEST_F(FusionBag, DpnFuseWritesTheGridAndTheScans) {
  const auto r = tools::runCommand(std::string(DPN_TOOL) + " fuse --bag " + path("laser_blind.bag") + " --out-grid " +
                                   path("grid.png") + " --out-scan " + path("scans.json") + " --every 10");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fused 100 scans (0 without a pose) and 51 depth frames (0 dropped)"), std::string::npos)
      << r.output;
  const cv::Mat grid = cv::imread(path("grid.png"), cv::IMREAD_COLOR);
  ASSERT_EQ(grid.cols, 200);
  ASSERT_EQ(grid.rows, 200);
  const auto j = io::readJson(path("scans.json"));
  EXPECT_EQ(j.at("frame"), "laser");
  ASSERT_EQ(j.at("scans").size(), 10u);
  const auto& s = j.at("scans").back();
  EXPECT_EQ(s.at("ranges").size(), s.at("virtual").size());
  // Red: cells only the Kinect found occupied; the table top alone covers 24 x 16 cells.
  int red = 0;
  for (int y = 0; y < grid.rows; ++y)
    for (int x = 0; x < grid.cols; ++x) red += grid.at<cv::Vec3b>(y, x) == cv::Vec3b(0, 0, 230);
  EXPECT_GT(red, 24 * 16);
}

TEST_F(FusionBag, ScansWithoutAPoseAreDroppedAndCounted) {
  {
    rosbag::Bag bag(path("no_tf.bag"), rosbag::bagmode::Write);
    sensor_msgs::LaserScan s;
    s.header.frame_id = "laser";
    s.angle_min = -1;
    s.angle_increment = 0.1;
    s.range_min = 0.1;
    s.range_max = 8;
    s.ranges.assign(21, 2.0f);
    for (int i = 1; i <= 3; ++i) {
      s.header.stamp = ros::Time(i);
      bag.write("/scan", s.header.stamp, s);
    }
  }
  GridFusion fusion;
  const auto summary = ros_conv::fuseBag(path("no_tf.bag"), {}, fusion);
  EXPECT_EQ(summary.scans, 3u);
  EXPECT_EQ(summary.dropped_scans, 3u);
  const auto r =
      tools::runCommand(std::string(DPN_TOOL) + " fuse --bag " + path("no_tf.bag") + " --out-grid " + path("x.png"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("no scan"), std::string::npos) << r.output;
  EXPECT_EQ(tools::runCommand(std::string(DPN_TOOL) + " fuse --bag " + path("no_tf.bag")).exit_code, 2);
  EXPECT_EQ(
      tools::runCommand(std::string(DPN_TOOL) + " fuse --bag " + path("missing.bag") + " --out-grid " + path("x.png"))
          .exit_code,
      1);
  EXPECT_EQ(tools::runCommand(std::string(DPN_TOOL) + " fuse --bag " + path("no_tf.bag") + " --out-grid " +
                              path("x.png") + " --resolution -1")
                .exit_code,
            2);
}
