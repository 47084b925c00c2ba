// Every entry point answers bad input (the README's "Bad input" table): absurd planning requests, paths too
// long to sample, camera infos too large or with absurd distortion, depth 0 pixels, footprints and scans whose
// numbers do not add up. Each is refused with a reason, before anything is allocated from it.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/io/camera_io.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/planning/planner_common.hpp"
#include "depth_polygon_nav/planning/planner_settings.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/grid_conversions.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "run_command.hpp"

using namespace depth_polygon_nav;
namespace fs = std::filesystem;

namespace {

// Owned by main(): a function-local static would be destroyed after class_loader's own statics at exit.
StrategyLoader<PlannerStrategy>* g_loader = nullptr;

const char* kPlanners[] = {"depth_polygon_nav/TangentVisibilityPlanner", "depth_polygon_nav/OmplPlanner",
                           "depth_polygon_nav/GridAStarPlanner"};

Polygon box(double x0, double y0, double x1, double y1) {
  return Polygon{0, {Point2(x0, y0), Point2(x1, y0), Point2(x1, y1), Point2(x0, y1)}};
}

PlanRequest request(const Point2& goal) {
  PlanRequest req;
  req.polygons = {box(1, -1, 2, 1)};
  req.goal = goal;
  req.radius = 0.2;
  req.time_budget = 1.0;
  return req;
}

}  // namespace

// --- planning ---------------------------------------------------------------------------------------------

TEST(BadPlanRequest, AbsurdOrFarGoalsAreInvalidInputQuicklyForEveryPlanner) {
  const std::vector<Point2> goals{{1e300, 1e300}, {1e6, 0}, {1e7, 0}, {1e155, 1e155}, {1e200, 0}, {2000, 0}};
  for (const char* type : kPlanners) {
    auto planner = g_loader->create(type, "planner", MapParameterSource());
    for (const Point2& goal : goals) {
      const auto t0 = std::chrono::steady_clock::now();
      const PlanResult r = planner->plan(request(goal));
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      EXPECT_EQ(r.status, PlanStatus::kInvalidInput) << type << " goal " << goal.transpose();
      EXPECT_NE(r.message.find("goal"), std::string::npos) << r.message;
      EXPECT_LT(s, 0.1) << type;
      EXPECT_TRUE(r.path.empty());
    }
  }
}

TEST(BadPlanRequest, AbsurdVertexIsNamed) {
  PlanRequest req = request(Point2(3, 0));
  req.polygons.push_back(box(1e6, 0, 1e6 + 1, 1));
  auto planner = g_loader->create(kPlanners[0], "planner", MapParameterSource());
  const PlanResult r = planner->plan(req);
  EXPECT_EQ(r.status, PlanStatus::kInvalidInput);
  EXPECT_NE(r.message.find("polygon 1"), std::string::npos) << r.message;
}

TEST(BadPlanRequest, CoordinatesUpToTheLimitPlanAndBeyondItAreNamed) {
  PlanRequest req;
  req.polygons = {box(kMaxCoordinate - 3, -1, kMaxCoordinate - 2, 1)};
  req.start = Point2(kMaxCoordinate - 5, 0);
  req.goal = Point2(kMaxCoordinate, 0);
  req.radius = 0.2;
  req.time_budget = 1.0;
  for (const char* type : kPlanners) {
    auto planner = g_loader->create(type, "planner", MapParameterSource());
    const PlanResult ok = planner->plan(req);
    EXPECT_EQ(ok.status, PlanStatus::kOk) << type << ": " << ok.message;
    PlanRequest beyond = req;
    beyond.goal.x() = std::nextafter(kMaxCoordinate, HUGE_VAL);
    PlanResult r = planner->plan(beyond);
    EXPECT_EQ(r.status, PlanStatus::kInvalidInput) << type;
    EXPECT_NE(r.message.find("goal ("), std::string::npos) << r.message;
    EXPECT_NE(r.message.find("is beyond 100000 m"), std::string::npos) << r.message;
    beyond = req;
    beyond.safety_radius = 2.0 * kMaxCoordinate;
    r = planner->plan(beyond);
    EXPECT_EQ(r.status, PlanStatus::kInvalidInput) << type;
    EXPECT_NE(r.message.find("safety radius"), std::string::npos) << r.message;
  }
}

TEST(BadPlanRequest, AFarButSaneGoalStillPlans) {
  auto planner = g_loader->create(kPlanners[0], "planner", MapParameterSource());
  const PlanResult r = planner->plan(request(Point2(900, 0)));
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  EXPECT_GT(r.length, 900.0);
}

TEST(BadPlanRequest, APathLongerThanTheLimitIsNoPath) {
  PlanRequest req = request(Point2(9, 0));
  req.polygons = {box(4.5, -30, 5.5, 30)};  // the detour is over 60 m
  req.max_path_length = 20.0;
  auto planner = g_loader->create(kPlanners[0], "planner", MapParameterSource());
  const PlanResult r = planner->plan(req);
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_NE(r.message.find("max_path_length"), std::string::npos) << r.message;
  req.max_path_length = 100.0;
  EXPECT_EQ(planner->plan(req).status, PlanStatus::kOk);
}

TEST(PathSample, RefusesBeforeAllocatingAndCountsInSizeT) {
  Path path;
  path.addSegment(Point2(0, 0), Point2(1e9, 0));  // 2e10 samples at 5 cm: more than an int holds
  EXPECT_THROW(path.sample(0.05), InputError);
  EXPECT_THROW(path.sample(1.0, 1000), InputError);
  Path km;
  km.addSegment(Point2(0, 0), Point2(1000, 0));
  EXPECT_EQ(km.sample(0.05).size(), 20001u);
  EXPECT_EQ(km.sample(100.0, 11).size(), 11u);
  EXPECT_THROW(km.sample(100.0, 10), InputError);
  Path inf;
  inf.addSegment(Point2(0, 0), Point2(std::numeric_limits<double>::infinity(), 0));
  EXPECT_THROW(inf.sample(0.05), InputError);
}

TEST(PlannerSettingsLimits, MaxPathLengthIsValidatedAndApplied) {
  MapParameterSource src;
  src.set("max_path_length", "50");
  PlanRequest req;
  PlannerSettings::from(src).applyTo(req);
  EXPECT_EQ(req.max_path_length, 50.0);
  for (const char* bad : {"0", "-1", "nan", "1e9"}) {
    MapParameterSource b;
    b.set("max_path_length", bad);
    try {
      PlannerSettings::from(b);
      ADD_FAILURE() << "max_path_length " << bad << " accepted";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("max_path_length"), std::string::npos) << e.what();
    }
  }
}

// --- perception --------------------------------------------------------------------------------------------

TEST(BadCamera, HugeCameraInfoIsRefusedBeforeAllocating) {
  CameraModel c = CameraModel::kinect(100000, 100000);
  try {
    DepthProjector p(c);
    ADD_FAILURE() << "100000x100000 camera accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_image_pixels"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DepthProjector(CameraModel::kinect(640, 4194304)), InputError);
  DepthProjectionParams p;
  p.max_image_pixels = 640 * 480;
  EXPECT_NO_THROW(DepthProjector(CameraModel::kinect(640, 480), p));
  EXPECT_THROW(DepthProjector(CameraModel::kinect(641, 480), p), InputError);
  p.max_image_pixels = 0;
  EXPECT_THROW(p.validate(), ParameterError);
}

TEST(BadCamera, AbsurdDistortionIsNamed) {
  CameraModel c = CameraModel::kinect();
  c.D = {1e6, 0, 0, 0, 0};
  try {
    c.validate();
    ADD_FAILURE() << "D[0] = 1e6 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("D[0]"), std::string::npos) << e.what();
  }
  c.D = {0.1, -0.2, 0, 0, 0.05};
  EXPECT_NO_THROW(c.validate());
}

TEST(DepthZero, IsNoReturnEvenWithMinRangeZero) {
  const CameraModel c = CameraModel::kinect(64, 48);
  DepthProjectionParams p;
  p.min_range = 0.0;
  p.h_min = -1.0;  // a band that contains the camera itself: a depth 0 point would be in it
  p.h_max = 10.0;  // the camera looks up (optical z = world z): the real return is at 2.5 m
  const DepthProjector projector(c, p);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation().z() = 0.5;
  std::vector<uint16_t> mm(64 * 48, 0);
  mm[100] = 2000;  // one real return
  DepthView v{DepthView::Encoding::kMillimetres16U, 64, 48, mm.data(), 64 * 2};
  const ProjectionResult r = projector.project(v, pose);
  EXPECT_EQ(r.counts.valid, 1u);
  EXPECT_EQ(r.points.size(), 1u);
  std::vector<float> m(64 * 48, 0.0f);
  DepthView f{DepthView::Encoding::kMetres32F, 64, 48, m.data(), 64 * 4};
  EXPECT_EQ(projector.project(f, pose).counts.valid, 0u);
}

TEST(RetainedBuffer, ShrinksAfterALargeFrame) {
  DepthProjectionParams p;
  p.h_min = -10;
  p.h_max = 10;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  ProjectionResult out;
  {
    const DepthProjector big(CameraModel::kinect(2000, 1500), p);
    std::vector<uint16_t> mm(2000 * 1500, 1000);
    big.project(DepthView{DepthView::Encoding::kMillimetres16U, 2000, 1500, mm.data(), 4000}, pose, out);
    EXPECT_GE(out.points.capacity(), 2000u * 1500u);
  }
  const DepthProjector small(CameraModel::kinect(64, 48), p);
  std::vector<uint16_t> mm(64 * 48, 1000);
  small.project(DepthView{DepthView::Encoding::kMillimetres16U, 64, 48, mm.data(), 128}, pose, out);
  EXPECT_EQ(out.points.size(), 64u * 48u);
  EXPECT_LE(out.points.capacity(), 2u * 64u * 48u);
}

// An Azure Kinect NFOV depth camera's factory calibration (rational_polynomial, strong barrel distortion).
TEST(Undistortion, ConvergesToAHundredthOfAPixelUnderStrongRationalDistortion) {
  CameraModel c;
  c.width = 640;
  c.height = 576;
  c.fx = 504.34;
  c.fy = 504.45;
  c.cx = 320.82;
  c.cy = 335.93;
  c.distortion_model = "rational_polynomial";
  c.D = {5.4101, 3.5620, -6.41e-05, 6.14e-05, 0.1797, 5.7410, 5.3837, 0.9512};
  const DepthProjector projector(c, DepthProjectionParams{});
  double worst = 0.0;
  size_t refused = 0;
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      Eigen::Vector2d ray;
      if (!projector.ray(u, v, ray)) {
        ++refused;
        continue;
      }
      worst = std::max(worst, (c.pixel(ray) - Eigen::Vector2d(u, v)).norm());
    }
  EXPECT_LE(worst, DepthProjector::kMaxUndistortionError);
  EXPECT_EQ(refused, 0u);
  // OpenCV's own iteration, for comparison: what the refinement is for.
  std::vector<cv::Point2f> corner{cv::Point2f(0, 0)}, ray;
  cv::undistortPoints(corner, ray, cv::Matx33d(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1), c.D);
  const double cv_error = (c.pixel(Eigen::Vector2d(ray[0].x, ray[0].y)) - Eigen::Vector2d(0, 0)).norm();
  RecordProperty("opencv_default_corner_error_px", std::to_string(cv_error));
}

// --- message conversions ----------------------------------------------------------------------------------

ViewFootprintStamped goodFootprint() {
  ViewFootprintStamped m;
  m.bearings = {-0.5, 0.0, 0.5};
  m.near = {0.6, 0.6, std::numeric_limits<double>::infinity()};
  m.far = {3.0, 3.1, 0.0};
  return m;
}

TEST(FootprintMessage, AbsurdRangesAndBearingsAreRefused) {
  EXPECT_NO_THROW(ros_conv::fromMsg(goodFootprint()));
  ViewFootprintStamped m = goodFootprint();
  m.far[1] = 1e30;
  EXPECT_THROW(ros_conv::fromMsg(m), InputError);
  m = goodFootprint();
  m.bearings = {-3000, 0, 3000};
  EXPECT_THROW(ros_conv::fromMsg(m), InputError);
  m = goodFootprint();
  m.near[0] = std::nan("");
  EXPECT_THROW(ros_conv::fromMsg(m), InputError);
  m = goodFootprint();
  m.apex.x = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ros_conv::fromMsg(m), InputError);
}

TEST(FootprintMessage, AProjectedFootprintPassesItsOwnCheck) {
  const CameraModel c = CameraModel::kinect();
  const DepthProjector projector(c);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z forward along world x
  pose.translation().z() = 0.6;
  std::vector<uint16_t> mm(c.width * c.height, 2500);
  const ProjectionResult r = projector.project(
      DepthView{DepthView::Encoding::kMillimetres16U, c.width, c.height, mm.data(), static_cast<size_t>(c.width) * 2},
      pose);
  ASSERT_FALSE(r.footprint.empty());
  EXPECT_NO_THROW(ros_conv::fromMsg(ros_conv::toMsg(r.footprint, std_msgs::Header())));
}

TEST(ScanMessage, AnglesThatDoNotMatchTheRangesAreRefused) {
  sensor_msgs::LaserScan s;
  s.angle_min = -M_PI / 2;
  s.angle_increment = M_PI / 359;
  s.angle_max = M_PI / 2;
  s.range_min = 0.1f;
  s.range_max = 10.0f;
  s.ranges.assign(360, 1.0f);
  EXPECT_NO_THROW(ros_conv::fromMsg(s));
  s.ranges.assign(10000, 1.0f);
  EXPECT_THROW(ros_conv::fromMsg(s), InputError);
  s.ranges.assign(361, 1.0f);  // angle_max one beam short, as some drivers write it
  EXPECT_NO_THROW(ros_conv::fromMsg(s));
  s.ranges.assign(360, 1.0f);
  s.angle_increment = 0.0f;
  EXPECT_THROW(ros_conv::fromMsg(s), InputError);
  s.angle_increment = M_PI / 359;
  s.angle_max = 3000.0f;
  EXPECT_THROW(ros_conv::fromMsg(s), InputError);
  // What the grid fusion publishes reads back.
  PlanarScan virtual_scan;
  virtual_scan.angle_min = -1.0;
  virtual_scan.angle_increment = 0.001;
  virtual_scan.range_min = 0.1;
  virtual_scan.range_max = 5.0;
  virtual_scan.ranges.assign(2001, 2.0f);
  EXPECT_NO_THROW(ros_conv::fromMsg(ros_conv::toMsg(virtual_scan, std_msgs::Header())));
}

// --- the dpn tool ---------------------------------------------------------------------------------------------

class CliBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dpn_cli_bad_input_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  tools::CommandOutput dpn(const std::string& args) const {
    return tools::runCommand(std::string(DPN_TOOL) + " " + args);
  }
  fs::path dir_;
};

TEST_F(CliBadInput, PlanWithAbsurdGoalsIsInvalidInputNotACrash) {
  for (const char* goal : {"1e155,1e155", "1e200,0", "1e6,0"}) {
    const auto r = dpn(std::string("plan --polygons data/planning/two_boxes.json --start -0.5,0 --goal ") + goal +
                       " --radius 0.2 --out " + path("plan.json"));
    EXPECT_EQ(r.exit_code, 3) << goal << ": " << r.output;
    EXPECT_NE(r.output.find("invalid_input"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("length_error"), std::string::npos) << r.output;
    EXPECT_EQ(io::readJson(path("plan.json")).at("status"), "invalid_input");
  }
}

TEST_F(CliBadInput, ProjectWithMinRangeZeroDropsDepthZero) {
  const CameraModel c = CameraModel::kinect();
  io::writeCameraInfoYaml(path("camera.yaml"), c);
  cv::imwrite(path("zero.png"), cv::Mat(c.height, c.width, CV_16UC1, cv::Scalar(0)));
  const auto r = dpn("project --depth " + path("zero.png") + " --camera-info " + path("camera.yaml") +
                     " --camera-pose 0,0,0.5,0,0,0 --min-range 0 --h-min -1 --h-max 2 --out " + path("p.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = io::readJson(path("p.json"));
  EXPECT_EQ(j.at("counts").at("valid"), 0);
  EXPECT_EQ(j.at("counts").at("in_band"), 0);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  StrategyLoader<PlannerStrategy> loader("depth_polygon_nav::PlannerStrategy");
  g_loader = &loader;
  return RUN_ALL_TESTS();
}
