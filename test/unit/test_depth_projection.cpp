// Depth projection (thesis eq. 3.9-3.14): known planes, round trips, distortion, the height band, the view
// footprint and every bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <random>

#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/common/pose.hpp"
#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "depth_polygon_nav/io/camera_io.hpp"

using namespace depth_polygon_nav;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Optical frame of a camera body at (x, y, z) with the given pitch (positive looks down) and yaw.
Eigen::Isometry3d opticalPose(double x, double y, double z, double pitch = 0, double yaw = 0) {
  return poseFromXyzRpy(x, y, z, 0, pitch, yaw) * RobotGeometry::cameraLinkToOptical();
}

cv::Mat constantDepth(const CameraModel& c, float metres) {
  return cv::Mat(c.height, c.width, CV_32FC1, cv::Scalar(metres));
}

}  // namespace

TEST(DepthProjection, FrontoParallelWallLandsAtItsDistance) {
  const CameraModel cam = CameraModel::kinect();
  DepthProjectionParams p;
  p.h_min = 0.2;
  p.h_max = 1.2;
  const DepthProjector projector(cam, p);
  const cv::Mat depth = constantDepth(cam, 2.0f);
  const auto r = projector.project(io::depthView(depth), opticalPose(1.0, -0.5, 1.0));

  EXPECT_EQ(r.counts.pixels, 640u * 480u);
  EXPECT_EQ(r.counts.valid, 640u * 480u);
  // Rows whose world height 1 - 2 (v - cy) / fy lies strictly inside (0.2, 1.2).
  size_t rows = 0;
  for (int v = 0; v < cam.height; ++v) {
    const double z = 1.0 - 2.0 * (v - cam.cy) / cam.fy;
    rows += (z > 0.2 + 1e-6 && z < 1.2 - 1e-6) ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(r.counts.in_band), rows * 640.0, 2 * 640.0);
  ASSERT_FALSE(r.points.empty());
  double y_min = 1e9, y_max = -1e9;
  for (const auto& pt : r.points) {
    EXPECT_NEAR(pt.x(), 3.0, 1e-5);
    y_min = std::min(y_min, pt.y());
    y_max = std::max(y_max, pt.y());
  }
  // The wall spans the horizontal field of view: +-2 tan(28.5 deg) around y = -0.5.
  const double half = 2.0 * std::tan(28.5 * M_PI / 180.0);
  EXPECT_NEAR(y_max, -0.5 + half, 0.01);
  EXPECT_NEAR(y_min, -0.5 - half, 0.01);
}

TEST(DepthProjection, RoundTripThroughTheForwardModel) {
  // Random world points seen by a tilted, turned camera: project with eq. 3.7/3.8, write their depth into
  // the image, and the inverse projection must give the same world points back.
  const CameraModel cam = CameraModel::kinect();
  DepthProjectionParams p;
  p.h_min = -10;
  p.h_max = 10;
  p.max_range = 10;
  const DepthProjector projector(cam, p);
  const Eigen::Isometry3d world_T_opt = opticalPose(0.3, 0.2, 1.4, 0.4, 0.7);
  const Eigen::Isometry3d opt_T_world = world_T_opt.inverse();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(0.0f));
  std::vector<Eigen::Vector3d> expected;
  for (int k = 0; k < 200; ++k) {
    const int u = static_cast<int>((U(rng) * 0.5 + 0.5) * (cam.width - 1));
    const int v = static_cast<int>((U(rng) * 0.5 + 0.5) * (cam.height - 1));
    const double z = 1.0 + 2.0 * (U(rng) * 0.5 + 0.5);
    if (depth.at<float>(v, u) != 0.0f) continue;
    depth.at<float>(v, u) = static_cast<float>(z);
    const Eigen::Vector3d pc((u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z);
    const Eigen::Vector3d pw = world_T_opt * pc;
    // Forward model check (eq. 3.7/3.8) on the world point itself.
    const Eigen::Vector3d back = opt_T_world * pw;
    ASSERT_NEAR(cam.cx + cam.fx * back.x() / back.z(), u, 1e-6);
    ASSERT_NEAR(cam.cy + cam.fy * back.y() / back.z(), v, 1e-6);
    expected.push_back(pw);
  }
  const auto r = projector.project(io::depthView(depth), world_T_opt);
  ASSERT_EQ(r.points.size(), expected.size());
  // Output is in row-major image order; match each expected point to its nearest output.
  for (const auto& e : expected) {
    double best = 1e9;
    for (const auto& q : r.points) best = std::min(best, (q - e.head<2>()).norm());
    EXPECT_LT(best, 1e-5);
  }
}

TEST(DepthProjection, MillimetreAndMetreImagesAgree) {
  const CameraModel cam = CameraModel::kinect(160, 120);
  const DepthProjector projector(cam);
  cv::Mat mm(cam.height, cam.width, CV_16UC1), m(cam.height, cam.width, CV_32FC1);
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const uint16_t d = static_cast<uint16_t>(600 + 13 * u + 7 * v);
      mm.at<uint16_t>(v, u) = d;
      m.at<float>(v, u) = d / 1000.0f;
    }
  const auto pose = opticalPose(0, 0, 0.8, 0.2);
  const auto a = projector.project(io::depthView(mm), pose);
  const auto b = projector.project(io::depthView(m), pose);
  ASSERT_EQ(a.points.size(), b.points.size());
  ASSERT_GT(a.points.size(), 0u);
  for (size_t i = 0; i < a.points.size(); ++i) EXPECT_LT((a.points[i] - b.points[i]).norm(), 1e-5);
}

TEST(DepthProjection, PlumbBobRaysProjectBackOntoTheirPixels) {
  CameraModel cam = CameraModel::kinect(320, 240);
  cam.D = {-0.25, 0.08, 0.001, -0.0015, -0.01};
  DepthProjectionParams p;
  p.h_min = -10;
  p.h_max = 10;
  const DepthProjector projector(cam, p);
  // One valid pixel per image: its recovered camera point must re-project (with distortion) onto it.
  const cv::Matx33d K(cam.fx, 0, cam.cx, 0, cam.fy, cam.cy, 0, 0, 1);
  int checked = 0;
  double undistorted_shift = 0;
  for (int v = 5; v < cam.height; v += 57)
    for (int u = 3; u < cam.width; u += 71) {
      cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(0.0f));
      depth.at<float>(v, u) = 2.0f;
      const auto r = projector.project(io::depthView(depth), Eigen::Isometry3d::Identity());
      ASSERT_EQ(r.points.size(), 1u);
      // Identity pose: world = optical, so x, y are the optical x, y at Z = 2.
      std::vector<cv::Point3d> obj{{r.points[0].x(), r.points[0].y(), 2.0}};
      std::vector<cv::Point2d> img;
      cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cam.D, img);
      EXPECT_NEAR(img[0].x, u, 0.02);
      EXPECT_NEAR(img[0].y, v, 0.02);
      undistorted_shift = std::max(undistorted_shift, std::abs(r.points[0].x() - (u - cam.cx) / cam.fx * 2.0));
      ++checked;
    }
  EXPECT_GT(checked, 10);
  EXPECT_GT(undistorted_shift, 0.01);  // the distortion really changed the rays
}

TEST(DepthProjection, HeightBandIsExclusiveAndInvalidDepthsAreDropped) {
  const CameraModel cam = CameraModel::kinect(64, 48);
  DepthProjectionParams p;
  p.h_min = 0.5;
  p.h_max = 1.5;
  const DepthProjector projector(cam, p);
  cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(2.0f));
  depth.at<float>(0, 0) = 0.0f;
  depth.at<float>(0, 1) = static_cast<float>(kNaN);
  depth.at<float>(0, 2) = std::numeric_limits<float>::infinity();
  depth.at<float>(0, 3) = 0.49f;  // nearer than min_range
  depth.at<float>(0, 4) = 3.51f;  // beyond max_range
  const auto r = projector.project(io::depthView(depth), opticalPose(0, 0, 1.0));
  EXPECT_EQ(r.counts.valid, 64u * 48u - 5u);
  for (const auto& pt : r.points) EXPECT_NEAR(pt.x(), 2.0, 1e-5);
  // With the camera at 1.0 m looking level, the band (0.5, 1.5) keeps rows with |v - cy| < 0.25 fy.
  size_t expected = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      if (v == 0 && u < 5) continue;
      const double z = 1.0 - 2.0 * (v - cam.cy) / cam.fy;
      expected += (z > 0.5 && z < 1.5) ? 1 : 0;
    }
  EXPECT_EQ(r.counts.in_band, expected);

  // A camera looking at the floor from 1 m: the floor (z = 0) is never an obstacle.
  cv::Mat floor(cam.height, cam.width, CV_32FC1, cv::Scalar(1.0f));
  const auto down = projector.project(io::depthView(floor), opticalPose(0, 0, 1.0, M_PI / 2));
  EXPECT_EQ(down.counts.in_band, 0u);
}

TEST(DepthProjection, AllInvalidImageGivesNothingAndNoFootprint) {
  const CameraModel cam = CameraModel::kinect(64, 48);
  const DepthProjector projector(cam);
  cv::Mat depth(cam.height, cam.width, CV_16UC1, cv::Scalar(0));
  const auto r = projector.project(io::depthView(depth), opticalPose(0, 0, 1));
  EXPECT_EQ(r.counts.valid, 0u);
  EXPECT_TRUE(r.points.empty());
  EXPECT_FALSE(r.footprint.contains(Point2(1.0, 0.0)));
}

TEST(DepthProjection, FootprintStopsBehindTheNearestObstacle) {
  const CameraModel cam = CameraModel::kinect(160, 120);
  DepthProjectionParams p;
  p.h_min = 0.1;
  p.h_max = 1.5;
  p.footprint_margin = 0.05;
  const DepthProjector projector(cam, p);
  // Ray-cast a floor, a wall at x = 1.2 on the left (y > 0) and a wall at x = 3 on the right, seen by a
  // camera 1 m up looking 30 degrees down.
  const Eigen::Isometry3d pose = opticalPose(0, 0, 1.0, 30 * M_PI / 180);
  cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(0.0f));
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d d = pose.linear() * Eigen::Vector3d((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
      double t = d.z() < 0 ? -1.0 / d.z() : 1e9;
      const double wall = d.y() > 0 ? 1.2 : 3.0;
      if (d.x() > 0) t = std::min(t, wall / d.x());
      depth.at<float>(v, u) = static_cast<float>(t);  // optical z of the hit = t for rays with z = 1
    }
  const auto r = projector.project(io::depthView(depth), pose);
  const ViewFootprint& fp = r.footprint;
  ASSERT_FALSE(fp.empty());
  EXPECT_NEAR(fp.centre_bearing, 0.0, 1e-9);
  EXPECT_TRUE(fp.contains(Point2(0.9, 0.2)));    // in front of the near wall
  EXPECT_TRUE(fp.contains(Point2(1.22, 0.2)));   // on it (within the margin)
  EXPECT_FALSE(fp.contains(Point2(1.6, 0.3)));   // hidden behind it
  EXPECT_TRUE(fp.contains(Point2(2.5, -0.5)));   // open side, before the far wall
  EXPECT_FALSE(fp.contains(Point2(3.5, -0.5)));  // behind the far wall
  EXPECT_FALSE(fp.contains(Point2(0.3, 0.0)));   // under the view: low obstacles there are not seen
  EXPECT_FALSE(fp.contains(Point2(1.0, 2.0)));   // outside the field of view
  EXPECT_FALSE(fp.contains(Point2(-1.0, 0.0)));  // behind the camera
  EXPECT_GT(fp.outline().size(), 4u);
}

TEST(DepthProjection, BadInputIsRefusedWithAReason) {
  CameraModel cam = CameraModel::kinect(64, 48);
  CameraModel zero = cam;
  zero.fx = 0;
  EXPECT_THROW(DepthProjector{zero}, InputError);
  CameraModel nan = cam;
  nan.cy = kNaN;
  EXPECT_THROW(DepthProjector{nan}, InputError);
  CameraModel bad_model = cam;
  bad_model.D = {0.1, 0, 0, 0, 0};
  bad_model.distortion_model = "fisheye-ish";
  EXPECT_THROW(DepthProjector{bad_model}, InputError);
  DepthProjectionParams inverted;
  inverted.h_min = 2;
  inverted.h_max = 1;
  EXPECT_THROW(DepthProjector(cam, inverted), ParameterError);

  const DepthProjector projector(cam);
  cv::Mat wrong_size(10, 10, CV_16UC1, cv::Scalar(1000));
  try {
    projector.project(io::depthView(wrong_size), Eigen::Isometry3d::Identity());
    FAIL() << "size mismatch accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("10x10"), std::string::npos) << e.what();
  }
  cv::Mat ok(cam.height, cam.width, CV_16UC1, cv::Scalar(1000));
  Eigen::Isometry3d nan_pose = Eigen::Isometry3d::Identity();
  nan_pose.translation().x() = kNaN;
  EXPECT_THROW(projector.project(io::depthView(ok), nan_pose), InputError);
  cv::Mat rgb(cam.height, cam.width, CV_8UC3);
  EXPECT_THROW(io::depthView(rgb), InputError);
}

// Found by fuzz_depth_projection: the projection loop works in float, so finite values beyond its range (a pose
// translation of 1e300 m, a focal length so small that the pixel rays overflow) gave infinite points.
TEST(DepthProjection, ValuesBeyondFloatRangeAreRefused) {
  const CameraModel cam = CameraModel::kinect(64, 48);
  const DepthProjector projector(cam);
  cv::Mat ok(cam.height, cam.width, CV_16UC1, cv::Scalar(1000));
  Eigen::Isometry3d far_pose = Eigen::Isometry3d::Identity();
  far_pose.translation().x() = 1e300;
  EXPECT_THROW(projector.project(io::depthView(ok), far_pose), InputError);
  CameraModel tiny = cam;
  tiny.fx = std::numeric_limits<double>::denorm_min();
  EXPECT_THROW(DepthProjector{tiny}, InputError);
}
