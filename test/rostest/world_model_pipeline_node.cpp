// Drives a real nodelet manager running WorldModel (FRA and AWR instances) and Polygonizer
// (world_model_pipeline.test): publishes obstacle clouds with view footprints, calls ~save/~load/~clear,
// moves the robot through tf, and checks world_points, polygons and polygon_markers; changes parameters live
// through ~set_parameters (dynamic_reconfigure), and reads /diagnostics.
//
// Scene (world frame, robot at the origin looking along +x), boxes of 16 x 16 points 2 cm apart:
//   A ahead at 1.0-1.3 m, C hidden behind A at 2.5-2.8 m, B to the left at 2.0-2.3 m, D to the right.
//   frame 1 sees A, B, C. frame 2 sees A again and D; B is gone, C stays hidden behind A.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <unistd.h>
#include <utility>

#include "depth_polygon_nav/LoadWorld.h"
#include "depth_polygon_nav/ObstaclePolygonArray.h"
#include "depth_polygon_nav/SaveWorld.h"
#include "depth_polygon_nav/ViewFootprintStamped.h"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"

using namespace depth_polygon_nav;

namespace {

struct Box {
  double x0, y0;
  Point2 centre() const { return Point2(x0 + 0.15, y0 + 0.15); }
  bool holds(const Point2& p) const {
    return p.x() > x0 - 0.01 && p.x() < x0 + 0.31 && p.y() > y0 - 0.01 && p.y() < y0 + 0.31;
  }
  Points2 points() const {
    Points2 out;
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 16; ++j) out.emplace_back(x0 + 0.005 + 0.02 * i, y0 + 0.005 + 0.02 * j);
    return out;
  }
};
const Box kA{1.0, -0.15}, kB{2.0, 0.8}, kC{2.5, -0.15}, kD{1.5, -0.6};
constexpr size_t kBoxPoints = 256;

Points2 join(std::initializer_list<Box> boxes) {
  Points2 out;
  for (const Box& b : boxes)
    for (const auto& p : b.points()) out.push_back(p);
  return out;
}

/// Apex at the origin, bearings +-0.6 rad; the bearings of A (|b| <= 0.16) end 5 cm behind A's front.
ViewFootprint frontView() {
  ViewFootprint f;
  for (int i = -30; i <= 30; ++i) {
    const double b = 0.02 * i;
    f.bearings.push_back(b);
    f.near.push_back(0.3);
    f.far.push_back(std::abs(b) <= 0.16 + 1e-9 ? 1.05 : 3.0);
  }
  return f;
}

size_t countIn(const Points2& pts, const Box& b) {
  size_t n = 0;
  for (const auto& p : pts) n += b.holds(p) ? 1 : 0;
  return n;
}

class Pipeline : public ::testing::Test {
 protected:
  void SetUp() override {
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("obstacle_points", 10);
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("scan", 10);
    footprint_pub_ = nh_.advertise<ViewFootprintStamped>("view_footprint", 10);
    awr_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("awr/obstacle_points", 10);
    world_sub_ = nh_.subscribe<sensor_msgs::PointCloud2>("world_points", 10, [this](const auto& m) {
      std::lock_guard<std::mutex> l(mutex_);
      world_ = *m;
      ++world_count_;
    });
    awr_sub_ = nh_.subscribe<sensor_msgs::PointCloud2>("awr/world_points", 10, [this](const auto& m) {
      std::lock_guard<std::mutex> l(mutex_);
      awr_ = *m;
    });
    polygons_sub_ = nh_.subscribe<ObstaclePolygonArray>("polygons", 10, [this](const auto& m) {
      std::lock_guard<std::mutex> l(mutex_);
      polygons_ = *m;
    });
    markers_sub_ = nh_.subscribe<visualization_msgs::MarkerArray>("polygon_markers", 10, [this](const auto& m) {
      std::lock_guard<std::mutex> l(mutex_);
      markers_ = *m;
    });
    setRobot(0.0, 0.0);
    ASSERT_TRUE(waitFor([&] {
      return cloud_pub_.getNumSubscribers() > 0 && footprint_pub_.getNumSubscribers() > 0 &&
             awr_pub_.getNumSubscribers() > 0 && world_count_ > 0 && markers_sub_.getNumPublishers() > 0;
    })) << "the nodelets did not come up";
  }

  // The subscriptions' callbacks write the members below them; end the subscriptions before those members
  // are destroyed, or a late message lands in freed memory (the spinner runs on other threads).
  void TearDown() override {
    for (ros::Subscriber* s : {&world_sub_, &awr_sub_, &polygons_sub_, &markers_sub_}) s->shutdown();
  }

  void setRobot(double x, double y) {
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = "odom";
    t.child_frame_id = "base_footprint";
    t.transform.translation.x = x;
    t.transform.translation.y = y;
    t.transform.rotation.w = 1.0;
    tf_.sendTransform(t);
  }

  bool waitFor(const std::function<bool()>& done, double seconds = 10.0) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end) {
      {
        std::lock_guard<std::mutex> l(mutex_);
        if (done()) return true;
      }
      ros::WallDuration(0.02).sleep();
    }
    std::lock_guard<std::mutex> l(mutex_);
    return done();
  }

  /// One frame to both instances: the FRA one with its footprint, the AWR one with the cloud alone.
  ros::Time publishFrame(const Points2& points, const ViewFootprint& footprint, const std::string& frame = "odom") {
    std_msgs::Header h;
    h.stamp = ros::Time::now();
    h.frame_id = frame;
    const auto cloud = ros_conv::toCloud(points, h);
    footprint_pub_.publish(ros_conv::toMsg(footprint, h));
    cloud_pub_.publish(cloud);
    awr_pub_.publish(cloud);
    return h.stamp;
  }

  bool worldAt(const ros::Time& stamp) { return world_.header.stamp == stamp; }

  /// Robot back at the origin, the world cleared and published empty.
  void restart() {
    setRobot(0.0, 0.0);
    std_srvs::Trigger clear;
    ASSERT_TRUE(ros::service::call("/world_model/clear", clear));
    ASSERT_TRUE(waitFor([&] { return world_count_ > 0 && ros_conv::fromCloud(world_).empty(); }));
  }
  Points2 world() {
    std::lock_guard<std::mutex> l(mutex_);
    return ros_conv::fromCloud(world_);
  }

  /// Whether every box in `present` has a polygon around its centre and no polygon holds a centre in `absent`.
  bool polygonsMatch(const ros::Time& stamp, std::initializer_list<Box> present, std::initializer_list<Box> absent) {
    if (polygons_.header.stamp != stamp || polygons_.polygons.size() != present.size()) return false;
    const Polygons polys = ros_conv::fromMsg(polygons_);
    auto covered = [&](const Box& b) {
      for (const auto& p : polys)
        if (containsPoint(p.vertices, b.centre())) return true;
      return false;
    };
    for (const Box& b : present)
      if (!covered(b)) return false;
    for (const Box& b : absent)
      if (covered(b)) return false;
    return true;
  }

  /// Sets one double of a node's dynamic_reconfigure server; returns the value the server holds afterwards.
  double reconfigure(const std::string& node, const std::string& name, double value) {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
    const std::string service = node + "/set_parameters";
    EXPECT_TRUE(ros::service::waitForService(service, ros::Duration(5.0))) << service;
    EXPECT_TRUE(ros::service::call(service, srv)) << service;
    for (const auto& d : srv.response.config.doubles)
      if (d.name == name) return d.value;
    ADD_FAILURE() << service << " did not answer with " << name;
    return std::nan("");
  }

  template <class Srv>
  Srv call(const std::string& name, const std::string& path) {
    Srv srv;
    srv.request.path = path;
    EXPECT_TRUE(ros::service::waitForService(name, ros::Duration(5.0))) << name;
    EXPECT_TRUE(ros::service::call(name, srv)) << name;
    return srv;
  }

  ros::NodeHandle nh_;
  tf2_ros::StaticTransformBroadcaster tf_;
  ros::Publisher cloud_pub_, footprint_pub_, awr_pub_, scan_pub_;
  ros::Subscriber world_sub_, awr_sub_, polygons_sub_, markers_sub_;
  std::mutex mutex_;
  sensor_msgs::PointCloud2 world_, awr_;
  size_t world_count_ = 0;
  ObstaclePolygonArray polygons_;
  visualization_msgs::MarkerArray markers_;
};

TEST_F(Pipeline, FraForgetsWhatMovedKeepsWhatIsHiddenAndPolygonizes) {
  // Frame 1: nothing stored yet, so the footprint removes nothing.
  const ros::Time t1 = publishFrame(join({kA, kB, kC}), frontView());
  ASSERT_TRUE(waitFor([&] { return worldAt(t1); })) << "no world_points for frame 1";
  EXPECT_EQ(world().size(), 3 * kBoxPoints);
  ASSERT_TRUE(waitFor([&] {
    return polygonsMatch(t1, {kA, kB, kC}, {kD});
  })) << "expected 3 polygons around A, B, C at frame 1, got "
      << polygons_.polygons.size();
  // Markers are computed only for a connected subscriber (SetUp waited for it), after the polygons.
  ASSERT_TRUE(waitFor([&] { return !markers_.markers.empty() && markers_.markers.back().header.stamp == t1; }))
      << "no polygon_markers for frame 1";
  {
    std::lock_guard<std::mutex> l(mutex_);
    EXPECT_EQ(markers_.markers.front().action, visualization_msgs::Marker::DELETEALL);
    size_t strips = 0, clusters = 0;
    for (const auto& m : markers_.markers) {
      strips += m.ns == "polygons" && m.type == visualization_msgs::Marker::LINE_STRIP ? 1 : 0;
      clusters += m.ns == "clusters" && m.type == visualization_msgs::Marker::POINTS ? 1 : 0;
    }
    EXPECT_EQ(strips, 3u);
    EXPECT_EQ(clusters, 3u);
  }

  // Frame 2: A seen again, D new, B gone from its place; C is behind A, out of view.
  const ros::Time t2 = publishFrame(join({kA, kD}), frontView());
  ASSERT_TRUE(waitFor([&] { return worldAt(t2); })) << "no world_points for frame 2";
  const Points2 fra = world();
  EXPECT_EQ(countIn(fra, kA), kBoxPoints);
  EXPECT_EQ(countIn(fra, kB), 0u) << "B was in view and not seen again: FRA must forget it";
  EXPECT_EQ(countIn(fra, kC), kBoxPoints) << "C is hidden behind A: FRA must keep it";
  EXPECT_EQ(countIn(fra, kD), kBoxPoints);
  EXPECT_EQ(fra.size(), 3 * kBoxPoints);
  EXPECT_TRUE(waitFor([&] {
    return polygonsMatch(t2, {kA, kC, kD}, {kB});
  })) << "expected 3 polygons around A, C, D at frame 2, got "
      << polygons_.polygons.size();

  // AWR got the same clouds without footprints and keeps everything (A twice is deduplicated).
  ASSERT_TRUE(waitFor([&] { return awr_.header.stamp == t2; }));
  {
    std::lock_guard<std::mutex> l(mutex_);
    const Points2 awr = ros_conv::fromCloud(awr_);
    EXPECT_EQ(awr.size(), 4 * kBoxPoints);
    EXPECT_EQ(countIn(awr, kB), kBoxPoints);
  }

  // Save, a failed load (world unchanged), clear, load back.
  const std::string path = "/tmp/dpn_world_pipeline_" + std::to_string(::getpid()) + ".json";
  const auto saved = call<SaveWorld>("/world_model/save", path);
  EXPECT_TRUE(saved.response.success) << saved.response.message;

  const auto bad = call<LoadWorld>("/world_model/load", "/nonexistent/dir/world.json");
  EXPECT_FALSE(bad.response.success);
  EXPECT_NE(bad.response.message.find("/nonexistent/dir/world.json"), std::string::npos) << bad.response.message;
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(world().size(), 3 * kBoxPoints);

  std_srvs::Trigger clear;
  ASSERT_TRUE(ros::service::call("/world_model/clear", clear));
  EXPECT_TRUE(clear.response.success);
  ASSERT_TRUE(waitFor([&] { return world_.width * world_.height == 0; })) << "clear did not empty world_points";
  EXPECT_TRUE(waitFor([&] { return polygons_.polygons.empty(); })) << "polygons remain after clear";

  const auto loaded = call<LoadWorld>("/world_model/load", path);
  EXPECT_TRUE(loaded.response.success) << loaded.response.message;
  ASSERT_TRUE(waitFor([&] { return world_.width * world_.height == 3 * kBoxPoints; }));
  auto asSet = [](const Points2& pts) {
    std::set<std::pair<float, float>> s;
    for (const auto& p : pts) s.emplace(static_cast<float>(p.x()), static_cast<float>(p.y()));
    return s;
  };
  EXPECT_EQ(asSet(world()), asSet(fra));
  std::remove(path.c_str());
}

TEST_F(Pipeline, ALaserScanForgetsWhatItsBeamsCrossAndKeepsWhatTheyHit) {
  restart();
  geometry_msgs::TransformStamped laser;  // the laser at the robot, looking ahead
  laser.header.stamp = ros::Time::now();
  laser.header.frame_id = "base_footprint";
  laser.child_frame_id = "laser";
  laser.transform.rotation.w = 1.0;
  tf_.sendTransform(laser);
  const ros::Time t = publishFrame(join({kA, kB, kC}), ViewFootprint{});
  ASSERT_TRUE(waitFor([&] { return worldAt(t) && ros_conv::fromCloud(world_).size() == 3 * kBoxPoints; }));
  // A moved away: the beams over +-0.3 rad pass where it was and hit C's front at 2.5 m; B is beside the scan.
  sensor_msgs::LaserScan scan;
  scan.header.frame_id = "laser";
  scan.header.stamp = ros::Time::now();
  scan.angle_min = -0.3f;
  scan.angle_increment = 0.01f;
  scan.angle_max = 0.3f;
  scan.range_min = 0.05f;
  scan.range_max = 10.0f;
  scan.ranges.assign(61, 2.5f);
  scan_pub_.publish(scan);
  ASSERT_TRUE(waitFor([&] { return countIn(ros_conv::fromCloud(world_), kA) == 0; })) << "the scan did not clear A";
  const Points2 w = world();
  EXPECT_EQ(countIn(w, kB), kBoxPoints) << "B is outside the scan";
  EXPECT_EQ(countIn(w, kC), kBoxPoints) << "C is at and behind the hits";
}

TEST_F(Pipeline, AMovingObstacleLeavesNoTrail) {
  restart();
  // A 30 cm box walks across the view 1.5 m ahead, 5 cm per frame; each frame sees its front face (as a depth
  // camera does) and the ground to 3 m except behind the box. Only its last position may remain.
  auto front = [](const Box& b) {
    Points2 out;
    for (int j = 0; j < 16; ++j) out.emplace_back(b.x0 + 0.005, b.y0 + 0.005 + 0.02 * j);
    return out;
  };
  constexpr size_t kFacePoints = 16;
  Box last{1.5, -0.6};
  for (int k = 0; k <= 18; ++k) {
    last = Box{1.5, -0.6 + 0.05 * k};
    ViewFootprint f = frontView();
    for (size_t i = 0; i < f.bearings.size(); ++i) {
      const double lo = std::atan2(last.y0, 1.5), hi = std::atan2(last.y0 + 0.3, 1.5);
      // Behind the box's bearings the view ends 5 cm past its face (a range, so longer off the axis).
      f.far[i] = f.bearings[i] >= lo - 0.02 && f.bearings[i] <= hi + 0.02 ? 1.55 / std::cos(f.bearings[i]) : 3.0;
    }
    const ros::Time t = publishFrame(front(last), f);
    ASSERT_TRUE(waitFor([&] { return worldAt(t); })) << "no world_points for frame " << k;
  }
  const Points2 w = world();
  size_t trail = 0;
  for (const auto& p : w) trail += last.holds(p) ? 0 : 1;
  EXPECT_EQ(trail, 0u) << w.size() << " points stored, " << trail << " of them outside the box's last position";
  EXPECT_EQ(countIn(w, last), kFacePoints);

  // A long decay_time keeps the unconfirmed points for a while: the next step leaves the old box in place.
  EXPECT_DOUBLE_EQ(reconfigure("/world_model", "decay_time", 30.0), 30.0);
  const Box moved{1.5, last.y0 + 0.4};
  const ros::Time t = publishFrame(front(moved), frontView());
  ASSERT_TRUE(waitFor([&] { return worldAt(t); }));
  EXPECT_EQ(countIn(world(), last), kFacePoints) << "decay_time 30 s forgot a point 0.03 s after it was seen";
  EXPECT_DOUBLE_EQ(reconfigure("/world_model", "decay_time", 0.0), 0.0);
}

TEST_F(Pipeline, WhatWalksIsNotStoredWhatStandsIsOnceTheTrackerKnows) {
  ros::Publisher cloud = nh_.advertise<sensor_msgs::PointCloud2>("tracking/obstacle_points", 10);
  ros::Publisher footprint = nh_.advertise<ViewFootprintStamped>("tracking/view_footprint", 10);
  sensor_msgs::PointCloud2 latest;
  ros::Subscriber sub = nh_.subscribe<sensor_msgs::PointCloud2>("tracking/world_points", 10,
                                                                [&](const sensor_msgs::PointCloud2::ConstPtr& m) {
                                                                  std::lock_guard<std::mutex> l(mutex_);
                                                                  latest = *m;
                                                                });
  ASSERT_TRUE(waitFor([&] { return cloud.getNumSubscribers() > 0 && footprint.getNumSubscribers() > 0; }));
  // 30 Hz frames whose view ends at 0.5 m: nothing at 1.5 m is ever seen free, so only not storing it keeps
  // the walk out of the map.
  auto frame = [&](const Points2& points) {
    std_msgs::Header h;
    h.stamp = ros::Time::now();
    h.frame_id = "odom";
    ViewFootprint f = frontView();
    std::fill(f.far.begin(), f.far.end(), 0.5);
    footprint.publish(ros_conv::toMsg(f, h));
    cloud.publish(ros_conv::toCloud(points, h));
    ros::WallDuration(1.0 / 30).sleep();
  };
  // A person-sized box walks across at 0.9 m/s for 1.2 s, then stands for 3 s.
  Box walker{1.5, -0.6};
  for (int k = 0; k < 36; ++k) {
    walker = Box{1.5, -0.6 + 0.03 * k};
    frame(walker.points());
  }
  for (int k = 0; k < 90; ++k) frame(walker.points());
  ASSERT_TRUE(waitFor([&] { return countIn(ros_conv::fromCloud(latest), walker) == walker.points().size(); }))
      << "the standing box was not stored";
  waitFor([] { return false; }, 0.3);  // the last frames are in
  // Where it stands is stored, once the tracker knew it stands (2 s after it last moved: a walker turning
  // around or leaving the view is still for a moment); nothing of the walk, not even its first frames, before
  // its speed was known.
  const Points2 w = ros_conv::fromCloud(latest);
  EXPECT_EQ(countIn(w, walker), walker.points().size());
  EXPECT_EQ(w.size(), walker.points().size()) << "the walk left " << w.size() - countIn(w, walker) << " points";
}

TEST_F(Pipeline, BadInputKeepsTheWorldAndTheNodeRunning) {
  std_srvs::Trigger clear;
  ASSERT_TRUE(ros::service::call("/world_model/clear", clear));
  ASSERT_TRUE(waitFor([&] { return world_.width * world_.height == 0; }));

  // A cloud in another frame is refused; NaN points are dropped, the rest integrated.
  publishFrame(kA.points(), frontView(), "camera");
  Points2 with_nan = kD.points();
  with_nan.emplace_back(std::numeric_limits<double>::quiet_NaN(), 1.0);
  with_nan.emplace_back(2.0, std::numeric_limits<double>::quiet_NaN());
  ViewFootprint nothing_seen = frontView();
  for (auto& f : nothing_seen.far) f = 0.0;
  const ros::Time t = publishFrame(with_nan, nothing_seen);
  ASSERT_TRUE(waitFor([&] { return worldAt(t); }));
  const Points2 pts = world();
  EXPECT_EQ(pts.size(), kBoxPoints);
  EXPECT_EQ(countIn(pts, kD), kBoxPoints);

  // A malformed footprint (arrays of different lengths) drops that frame only.
  std_msgs::Header h;
  h.stamp = ros::Time::now();
  h.frame_id = "odom";
  auto fp = ros_conv::toMsg(frontView(), h);
  fp.far.pop_back();
  footprint_pub_.publish(fp);
  cloud_pub_.publish(ros_conv::toCloud(kB.points(), h));
  const ros::Time t_ok = publishFrame(kC.points(), frontView());
  ASSERT_TRUE(waitFor([&] { return worldAt(t_ok); }));
  const Points2 after = world();
  EXPECT_EQ(countIn(after, kB), 0u);
  EXPECT_EQ(countIn(after, kC), kBoxPoints);
}

TEST_F(Pipeline, WindowFollowsTheRobotFromTf) {
  const Box near_box{-1.0, 2.0};  // new to the AWR world, so it changes and is published
  const ros::Time t0 = publishFrame(near_box.points(), ViewFootprint{});
  ASSERT_TRUE(waitFor([&] { return awr_.header.stamp == t0; }));
  setRobot(10.0, 0.0);  // the AWR instance keeps points within 5 m of the robot
  ros::WallDuration(0.3).sleep();
  const Box far_box{10.5, 0.0};
  const ros::Time t1 = publishFrame(far_box.points(), ViewFootprint{});
  ASSERT_TRUE(waitFor([&] { return awr_.header.stamp == t1; }));
  std::lock_guard<std::mutex> l(mutex_);
  const Points2 awr = ros_conv::fromCloud(awr_);
  EXPECT_EQ(countIn(awr, kA), 0u) << "A is 9 m from the robot now";
  EXPECT_EQ(countIn(awr, near_box), 0u) << "near_box is 11 m from the robot now";
  EXPECT_EQ(countIn(awr, far_box), kBoxPoints);
  EXPECT_EQ(awr.size(), kBoxPoints);
}

TEST_F(Pipeline, LiveParametersChangeThePolygonsAndAnInvalidChangeIsRefused) {
  std_srvs::Trigger clear;
  ASSERT_TRUE(ros::service::call("/world_model/clear", clear));
  const ros::Time t = publishFrame(join({kA, kB, kC}), frontView());
  ASSERT_TRUE(waitFor([&] { return polygonsMatch(t, {kA, kB, kC}, {kD}); })) << "no polygons around A, B, C";

  // max_edge must be > 0 (ConcaveHull): refused, the old value stays and the polygonizer keeps running.
  EXPECT_DOUBLE_EQ(reconfigure("/polygonizer", "max_edge", 0.0), 0.2);
  double kept = 0.0;
  ASSERT_TRUE(ros::param::get("/polygonizer/max_edge", kept));
  EXPECT_DOUBLE_EQ(kept, 0.2);

  // Tiles of 10 cm split every 30 cm box: more polygons than boxes, from the same world points.
  EXPECT_DOUBLE_EQ(reconfigure("/polygonizer", "max_polygon_extent", 0.1), 0.1);
  EXPECT_TRUE(waitFor([&] { return polygons_.polygons.size() >= 3 * 4; }))
      << "max_polygon_extent 0.1 gave " << polygons_.polygons.size() << " polygons";
  EXPECT_DOUBLE_EQ(reconfigure("/polygonizer", "max_polygon_extent", 1.5), 1.5);
  // eps smaller than the 2 cm point spacing: every point is noise to DBSCAN. The noise's own small polygons
  // (noise_radius) still cover each box, so a mistuned eps opens no way through them; without them nothing is left.
  EXPECT_DOUBLE_EQ(reconfigure("/polygonizer", "eps", 0.01), 0.01);
  EXPECT_TRUE(waitFor([&] {
    return polygonsMatch(t, {kA, kB, kC}, {kD});
  })) << "eps 0.01: "
      << polygons_.polygons.size() << " noise polygons, not one around each box";
  EXPECT_DOUBLE_EQ(reconfigure("/polygonizer", "noise_radius", 0.0), 0.0);
  EXPECT_TRUE(waitFor([&] { return polygons_.polygons.empty(); }))
      << "eps 0.01 without noise polygons left " << polygons_.polygons.size() << " polygons";

  EXPECT_DOUBLE_EQ(reconfigure("/polygonizer", "noise_radius", 0.05), 0.05);
  EXPECT_DOUBLE_EQ(reconfigure("/polygonizer", "eps", 0.05), 0.05);
  EXPECT_TRUE(waitFor([&] { return polygonsMatch(t, {kA, kB, kC}, {kD}); })) << "the old settings did not come back";
}

TEST_F(Pipeline, ANewResolutionRebinsTheStoredPointsInsteadOfDroppingThem) {
  std_srvs::Trigger clear;
  ASSERT_TRUE(ros::service::call("/world_model/clear", clear));
  const ros::Time t = publishFrame(join({kA, kB}), frontView());
  ASSERT_TRUE(waitFor([&] { return worldAt(t) && world_.width * world_.height == 2 * kBoxPoints; }));
  // 4 cm cells hold 2 x 2 of the 2 cm grid: a quarter of the points stay, spread over both boxes.
  EXPECT_DOUBLE_EQ(reconfigure("/world_model", "resolution", 0.04), 0.04);
  EXPECT_TRUE(waitFor([&] { return world_.width * world_.height == 2 * kBoxPoints / 4; }))
      << "world has " << world_.width * world_.height << " points after re-binning";
  const Points2 rebinned = world();
  EXPECT_EQ(countIn(rebinned, kA), kBoxPoints / 4);
  EXPECT_EQ(countIn(rebinned, kB), kBoxPoints / 4);
  // A window or mode change keeps every stored point.
  EXPECT_DOUBLE_EQ(reconfigure("/world_model", "window_radius", 1.0), 1.0);
  EXPECT_DOUBLE_EQ(reconfigure("/world_model", "resolution", 0.01), 0.01);
  EXPECT_DOUBLE_EQ(reconfigure("/world_model", "window_radius", 0.0), 0.0);
  ros::WallDuration(0.3).sleep();
  EXPECT_EQ(world().size(), 2 * kBoxPoints / 4);
}

TEST_F(Pipeline, ABadParameterAtLoadIsAnErrorOnDiagnosticsAndTheOthersRun) {
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> latest;  // by hardware id
  ros::Subscriber sub = nh_.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 50, [&](const auto& m) {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& s : m->status) latest[s.hardware_id] = s;
  });
  auto level = [&](const std::string& id) { return latest.count(id) ? static_cast<int>(latest[id].level) : -1; };
  ASSERT_TRUE(waitFor([&] { return level("/world_model_bad") >= 0 && level("/world_model") >= 0; }))
      << "no diagnostics from /world_model_bad and /world_model";
  {
    std::lock_guard<std::mutex> l(mutex_);
    EXPECT_EQ(level("/world_model_bad"), diagnostic_msgs::DiagnosticStatus::ERROR);
    EXPECT_NE(latest["/world_model_bad"].message.find("resolution"), std::string::npos)
        << latest["/world_model_bad"].message;
    EXPECT_NE(level("/world_model"), diagnostic_msgs::DiagnosticStatus::ERROR) << latest["/world_model"].message;
  }
  // It did not start: nothing subscribes its input. The good instance still integrates.
  EXPECT_EQ(ros::topic::waitForMessage<sensor_msgs::PointCloud2>("bad/world_points", ros::Duration(0.5)), nullptr);
  const ros::Time t = publishFrame(kD.points(), ViewFootprint{});
  EXPECT_TRUE(waitFor([&] { return worldAt(t); }));

  // A good value through dynamic_reconfigure starts it.
  EXPECT_DOUBLE_EQ(reconfigure("/world_model_bad", "resolution", 0.02), 0.02);
  EXPECT_TRUE(waitFor([&] { return level("/world_model_bad") != diagnostic_msgs::DiagnosticStatus::ERROR; }))
      << latest["/world_model_bad"].message;
  EXPECT_NE(ros::topic::waitForMessage<sensor_msgs::PointCloud2>("bad/world_points", ros::Duration(5.0)), nullptr);
  sub.shutdown();
}

TEST_F(Pipeline, MarkersAreComputedOnlyWhileSomeoneSubscribes) {
  ros::Publisher in = nh_.advertise<sensor_msgs::PointCloud2>("lazy/world_points", 1);
  ObstaclePolygonArray polygons;
  size_t markers = 0;
  ros::Subscriber polygons_sub = nh_.subscribe<ObstaclePolygonArray>("lazy/polygons", 5, [&](const auto& m) {
    std::lock_guard<std::mutex> l(mutex_);
    polygons = *m;
  });
  ASSERT_TRUE(waitFor([&] { return in.getNumSubscribers() > 0; }));
  auto send = [&](std::initializer_list<Box> boxes) {
    std_msgs::Header h;
    h.stamp = ros::Time::now();
    h.frame_id = "odom";
    in.publish(ros_conv::toCloud(join(boxes), h));
    return h.stamp;
  };
  const ros::Time t1 = send({kA, kB});
  ASSERT_TRUE(waitFor([&] { return polygons.header.stamp == t1 && polygons.polygons.size() == 2; }));

  // The publisher latches: had markers been computed for t1, a new subscriber would get them at once.
  visualization_msgs::MarkerArray last;
  ros::Subscriber markers_sub =
      nh_.subscribe<visualization_msgs::MarkerArray>("lazy/polygon_markers", 5, [&](const auto& m) {
        std::lock_guard<std::mutex> l(mutex_);
        last = *m;
        ++markers;
      });
  EXPECT_FALSE(waitFor([&] { return markers > 0; }, 1.0)) << "markers were published without a subscriber";

  const ros::Time t2 = send({kA, kB, kC});
  EXPECT_TRUE(waitFor([&] { return markers > 0; })) << "no markers for a subscriber";
  {
    std::lock_guard<std::mutex> l(mutex_);
    ASSERT_FALSE(last.markers.empty());
    EXPECT_EQ(last.markers.back().header.stamp, t2);
  }
  markers_sub.shutdown();
  polygons_sub.shutdown();
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "world_model_pipeline_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  ros::shutdown();
  return result;
}
