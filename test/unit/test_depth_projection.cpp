// Depth projection (thesis eq. 3.9-3.14): known planes, round trips, distortion, the height band, the view
// footprint, every bad input, and the float SIMD loop against a double-precision reference on realistic frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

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

TEST(DepthProjection, WithoutAMinimumRangeOnlyZeroIsNoReturn) {
  // min_range 0: the loop's one lower comparison must still drop 0 and -0, and keep the smallest positive depth.
  const CameraModel cam = CameraModel::kinect(64, 48);
  DepthProjectionParams p;
  p.min_range = 0.0;
  p.h_min = -10.0;
  p.h_max = 10.0;
  const DepthProjector projector(cam, p);
  cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(0.0f));
  depth.at<float>(0, 0) = -0.0f;
  depth.at<float>(0, 1) = std::numeric_limits<float>::denorm_min();
  depth.at<float>(0, 2) = std::numeric_limits<float>::min();
  depth.at<float>(0, 3) = -1.0f;
  const auto r = projector.project(io::depthView(depth), opticalPose(0, 0, 1.0));
  EXPECT_EQ(r.counts.valid, 2u);
  EXPECT_EQ(r.counts.in_band, 2u);
  // The same through a minimum range below float's smallest positive value.
  p.min_range = 1e-300;
  const auto tiny = DepthProjector(cam, p).project(io::depthView(depth), opticalPose(0, 0, 1.0));
  EXPECT_EQ(tiny.counts.valid, 2u);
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

// --- the float SIMD loop against a double-precision reference --------------------------------------------

namespace {

/// A depth image in memory with any row step (odd ones leave rows unaligned), in either encoding.
struct DepthImage {
  DepthView::Encoding encoding = DepthView::Encoding::kMillimetres16U;
  int width = 0, height = 0;
  size_t step = 0;
  std::vector<uint8_t> bytes;

  double metres(int u, int v) const {  // as a driver means it, in double
    const uint8_t* p = bytes.data() + static_cast<size_t>(v) * step;
    if (encoding == DepthView::Encoding::kMillimetres16U) {
      uint16_t mm;
      std::memcpy(&mm, p + 2 * u, 2);
      return mm / 1000.0;
    }
    float m;
    std::memcpy(&m, p + 4 * u, 4);
    return m;
  }
  DepthView view() const { return DepthView{encoding, width, height, bytes.data(), step}; }
};

DepthImage fromMat(const cv::Mat& m, size_t padding = 0) {
  DepthImage d;
  d.encoding = m.type() == CV_32FC1 ? DepthView::Encoding::kMetres32F : DepthView::Encoding::kMillimetres16U;
  d.width = m.cols;
  d.height = m.rows;
  d.step = m.cols * m.elemSize() + padding;
  d.bytes.assign(d.step * m.rows, 0xAB);
  for (int v = 0; v < m.rows; ++v) std::memcpy(d.bytes.data() + v * d.step, m.ptr(v), m.cols * m.elemSize());
  return d;
}

struct KinectFrame {
  CameraModel camera;
  Eigen::Isometry3d pose;
  cv::Mat mm;
};

/// The bundled simulated thesis-room frame (Kinect error model: noise, quantisation, holes).
KinectFrame kinectFrame() {
  KinectFrame f;
  f.camera = io::readCameraInfoYaml("data/kinect_frame/camera_info.yaml");
  f.mm = io::readDepthImage("data/kinect_frame/depth.png");
  std::ifstream in("data/kinect_frame/camera_pose.txt");
  double p[6];
  char comma;
  in >> p[0] >> comma >> p[1] >> comma >> p[2] >> comma >> p[3] >> comma >> p[4] >> comma >> p[5];
  EXPECT_TRUE(in) << "data/kinect_frame/camera_pose.txt";
  f.pose = poseFromXyzRpy(p[0], p[1], p[2], p[3], p[4], p[5]) * RobotGeometry::cameraLinkToOptical();
  return f;
}

/// 20% holes and 5% speckle at random on top of a frame.
cv::Mat withHolesAndSpeckle(const cv::Mat& mm, unsigned seed) {
  cv::Mat out = mm.clone();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  for (auto it = out.begin<uint16_t>(); it != out.end<uint16_t>(); ++it) {
    const double r = U(rng);
    if (r < 0.20)
      *it = 0;
    else if (r < 0.25)
      *it = static_cast<uint16_t>(500 + U(rng) * 5500);
  }
  return out;
}

/// Metres with NaN for no return, and the float values a driver should never send: inf, negative,
/// denormal, huge.
cv::Mat metresWithNaN(const cv::Mat& mm) {
  cv::Mat m(mm.rows, mm.cols, CV_32FC1);
  const float odd[] = {std::numeric_limits<float>::infinity(), -1.0f, 1e-40f, 1e30f, -0.0f};
  for (int i = 0; i < mm.rows * mm.cols; ++i) {
    const uint16_t d = mm.at<uint16_t>(i);
    m.at<float>(i) = d == 0 ? std::numeric_limits<float>::quiet_NaN() : d * 0.001f;
    if (i % 89 == 0) m.at<float>(i) = odd[(i / 89) % 5];
  }
  return m;
}

/// Tolerances of the comparison: a float world point is within a few ulp of the double one (~1e-6 m at
/// 3.5 m); a pixel this close to a range or band limit may fall either side of it.
constexpr double kPointTolerance = 1e-5;
constexpr double kEdge = 1e-5;

/// One pixel projected in double, each membership test as yes (sure) / maybe (within kEdge of a limit).
struct ReferencePixel {
  Eigen::Vector3d w;  ///< world point
  double r2;          ///< squared horizontal range from the camera's ground point
  bool valid_sure, band_maybe, band_sure;
};

/// False when the pixel is not even maybe valid (or its ray could not be undistorted).
bool referencePixel(const DepthProjector& projector, const DepthImage& image, const Eigen::Matrix3d& R,
                    const Eigen::Vector3d& t, int u, int v, ReferencePixel& px) {
  const CameraModel& cam = projector.camera();
  const DepthProjectionParams& p = projector.params();
  Eigen::Vector2d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy);
  if (cam.distorted() && !projector.ray(u, v, ray)) return false;  // its own test checks the undistortion
  const double d = image.metres(u, v);
  if (!(std::isfinite(d) && d > 0 && d >= p.min_range - kEdge && d <= p.max_range + kEdge)) return false;
  px.valid_sure = d >= p.min_range + kEdge && d <= p.max_range - kEdge;
  px.w = R * (d * Eigen::Vector3d(ray.x(), ray.y(), 1.0)) + t;
  px.band_maybe = px.w.z() > p.h_min - kEdge && px.w.z() < p.h_max + kEdge;
  px.band_sure = px.valid_sure && px.w.z() > p.h_min + kEdge && px.w.z() < p.h_max - kEdge;
  px.r2 = (px.w.head<2>() - t.head<2>()).squaredNorm();
  return true;
}

/// What the reference saw: per footprint bin the squared far and obstacle ranges, and the valid pixels, with
/// the doubtful pixels left out (strict) or counted (loose).
struct ReferenceFrame {
  explicit ReferenceFrame(int bins)
      : far_strict(bins, 0), far_loose(bins, 0), obstacle_strict(bins, HUGE_VAL), obstacle_loose(bins, HUGE_VAL) {}
  /// `sampled`: on a row the projector samples the far ends on.
  void add(const ReferencePixel& px, int b, bool sampled) {
    valid_strict += px.valid_sure;
    ++valid_loose;
    if (sampled) {
      far_loose[b] = std::max(far_loose[b], px.r2);
      if (px.valid_sure) far_strict[b] = std::max(far_strict[b], px.r2);
    }
    if (px.band_sure) {
      obstacle_strict[b] = std::min(obstacle_strict[b], px.r2);
      obstacle_loose[b] = std::min(obstacle_loose[b], px.r2);
    } else if (px.band_maybe) {
      obstacle_loose[b] = std::min(obstacle_loose[b], px.r2);
    }
  }
  std::vector<double> far_strict, far_loose, obstacle_strict, obstacle_loose;
  size_t valid_strict = 0, valid_loose = 0;
};

/// Walks every pixel of the reference against the projector's points (in image order) and counts; fills
/// `ref`. The largest point error (m), or nullopt when a pixel the reference keeps is missing.
std::optional<double> expectSamePoints(const DepthProjector& projector, const DepthImage& image,
                                       const Eigen::Isometry3d& pose, const ProjectionResult& r, ReferenceFrame& ref) {
  const CameraModel& cam = projector.camera();
  const int bins = std::min(projector.params().footprint_columns, cam.width);
  const Eigen::Matrix3d R = pose.linear();
  const Eigen::Vector3d t = pose.translation();
  size_t next = 0;
  double worst = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      ReferencePixel px;
      if (!referencePixel(projector, image, R, t, u, v, px)) continue;
      ref.add(px, static_cast<int>(static_cast<long>(u) * bins / cam.width), (v & 3) == 0 || v == cam.height - 1);
      if (px.band_sure) {
        if (next >= r.points.size()) {
          ADD_FAILURE() << "pixel " << u << "," << v << " missing";
          return std::nullopt;
        }
        worst = std::max(worst, (r.points[next++] - px.w.head<2>()).norm());
      } else if (px.band_maybe) {
        if (next < r.points.size() && (r.points[next] - px.w.head<2>()).norm() < 1e-4) ++next;
      }
    }
  EXPECT_EQ(next, r.points.size()) << "points beyond the reference's";
  EXPECT_GE(r.counts.valid, ref.valid_strict);
  EXPECT_LE(r.counts.valid, ref.valid_loose);
  EXPECT_EQ(r.counts.in_band, r.points.size());
  return worst;
}

struct ExpectedBin {
  double bearing, near, far_lo, far_hi;
};

/// Each bin's bearing (relative to centre_bearing), near end and far-end bounds, in increasing bearing as the
/// projector sorts them.
std::vector<ExpectedBin> expectedBins(const DepthProjector& projector, const Eigen::Isometry3d& pose,
                                      const ReferenceFrame& ref, double centre_bearing) {
  const CameraModel& cam = projector.camera();
  const DepthProjectionParams& p = projector.params();
  const Eigen::Matrix3d R = pose.linear();
  const Eigen::Vector3d t = pose.translation();
  const int bins = std::min(p.footprint_columns, cam.width);
  const int cy = std::clamp(static_cast<int>(std::lround(cam.cy)), 0, cam.height - 1);
  auto worldRay = [&](int u, int v) {
    Eigen::Vector2d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy);
    if (cam.distorted()) projector.ray(u, v, ray);
    return Eigen::Vector3d(R * Eigen::Vector3d(ray.x(), ray.y(), 1.0));
  };
  auto farEnd = [&](double far_sq, double obstacle_sq) {
    double f = far_sq > 0 ? std::sqrt(far_sq) + p.footprint_margin : 0.0;
    return obstacle_sq < HUGE_VAL ? std::min(f, std::sqrt(obstacle_sq) + p.footprint_margin) : f;
  };
  std::vector<ExpectedBin> expected;
  for (int b = 0; b < bins; ++b) {
    const int u = std::min(cam.width - 1, static_cast<int>((b + 0.5) * cam.width / bins));
    const Eigen::Vector3d centre = worldRay(u, cy), low = worldRay(u, cam.height - 1);
    double near = t.z() > p.h_min ? (low.z() < 0 ? (p.h_min - t.z()) / low.z() * low.head<2>().norm() : HUGE_VAL) : 0;
    near = std::max(near, p.min_range * low.head<2>().norm() / low.norm());
    const double bearing = std::remainder(std::atan2(centre.y(), centre.x()) - centre_bearing, 2 * M_PI);
    expected.push_back({bearing, near, farEnd(ref.far_strict[b], ref.obstacle_loose[b]),
                        farEnd(ref.far_loose[b], ref.obstacle_strict[b])});
  }
  std::sort(expected.begin(), expected.end(),
            [](const ExpectedBin& a, const ExpectedBin& b) { return a.bearing < b.bearing; });
  return expected;
}

void expectFootprint(const DepthProjector& projector, const Eigen::Isometry3d& pose, const ReferenceFrame& ref,
                     const ViewFootprint& fp) {
  const Eigen::Matrix3d R = pose.linear();
  EXPECT_NEAR(fp.centre_bearing, std::atan2(R(1, 2), R(0, 2)), 1e-12);
  EXPECT_EQ(fp.apex, Point2(pose.translation().x(), pose.translation().y()));
  const std::vector<ExpectedBin> expected = expectedBins(projector, pose, ref, fp.centre_bearing);
  EXPECT_EQ(fp.bearings.size(), expected.size());
  for (size_t i = 0; i < std::min(expected.size(), fp.bearings.size()); ++i) {
    EXPECT_NEAR(fp.bearings[i], expected[i].bearing, 1e-6) << "bin " << i;
    if (std::isinf(expected[i].near)) {
      EXPECT_TRUE(std::isinf(fp.near[i])) << "bin " << i;
    } else {
      EXPECT_NEAR(fp.near[i], expected[i].near, 1e-6) << "bin " << i;
    }
    EXPECT_GE(fp.far[i], expected[i].far_lo - kPointTolerance) << "bin " << i;
    EXPECT_LE(fp.far[i], expected[i].far_hi + kPointTolerance) << "bin " << i;
  }
}

/// The projection of every pixel in double, each membership test as yes / maybe (within kEdge of a
/// limit) / no, compared with what the projector gave. Returns the largest point error (m).
double expectMatchesReference(const DepthProjector& projector, const DepthImage& image, const Eigen::Isometry3d& pose,
                              const ProjectionResult& r) {
  ReferenceFrame ref(std::min(projector.params().footprint_columns, projector.camera().width));
  const std::optional<double> worst = expectSamePoints(projector, image, pose, r, ref);
  if (!worst) return HUGE_VAL;
  expectFootprint(projector, pose, ref, r.footprint);
  return *worst;
}

}  // namespace

TEST(FloatLoop, AgreesWithADoubleReferenceOnRealisticFrames) {
  const KinectFrame f = kinectFrame();
  CameraModel distorted = f.camera;
  distorted.D = {-0.25, 0.08, 0.001, -0.0015, -0.01};
  const cv::Mat holes = withHolesAndSpeckle(f.mm, 5);
  struct Case {
    const char* name;
    CameraModel camera;
    DepthImage image;
  };
  const Case cases[] = {
      {"kinect frame 16UC1", f.camera, fromMat(f.mm)},
      {"holes and speckle 16UC1, odd row step", f.camera, fromMat(holes, 1)},
      {"holes and speckle 32FC1 with NaN, inf, negative, denormal", f.camera, fromMat(metresWithNaN(holes))},
      {"plumb_bob distorted camera, 32FC1", distorted, fromMat(metresWithNaN(holes), 4)},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const DepthProjector projector(c.camera);
    ProjectionResult r;
    projector.project(c.image.view(), f.pose, r);
    ASSERT_GT(r.points.size(), 10000u);
    const double worst = expectMatchesReference(projector, c.image, f.pose, r);
    EXPECT_LT(worst, kPointTolerance);  // 10 um: float is plenty for a sensor with centimetre noise
    std::ostringstream m;
    m << worst;
    RecordProperty(std::string("worst_point_error_m ") + c.name, m.str());
  }
}

TEST(FloatLoop, OddSizesAndWideLimitsAgreeWithTheReference) {
  // A width that is no multiple of the SIMD width or the block, rows padded by an odd number of bytes,
  // min_range 0 (only 0 and NaN are no return), a band through the camera, more bins than 64.
  const CameraModel cam = CameraModel::kinect(203, 37);
  DepthProjectionParams p;
  p.min_range = 0.0;
  p.max_range = 7.0;
  p.h_min = -0.3;
  p.h_max = 2.5;
  p.footprint_columns = 150;
  const DepthProjector projector(cam, p);
  cv::Mat mm(cam.height, cam.width, CV_16UC1);
  std::mt19937 rng(9);
  for (auto it = mm.begin<uint16_t>(); it != mm.end<uint16_t>(); ++it) *it = rng() % 3 == 0 ? 0 : rng() % 8000;
  for (const auto& pose : {opticalPose(0.5, -1, 1.2, 0.3, 2.0), opticalPose(0, 0, 0.4, -0.4, -2.5)}) {
    for (const DepthImage& image : {fromMat(mm, 3), fromMat(metresWithNaN(mm), 1)}) {
      ProjectionResult r;
      projector.project(image.view(), pose, r);
      EXPECT_LT(expectMatchesReference(projector, image, pose, r), kPointTolerance);
    }
  }
}

TEST(FloatLoop, Sse2AndAvx2BuildsGiveTheSamePointsToTheBit) {
  const KinectFrame f = kinectFrame();
  DepthProjector wide(f.camera);
  if (!wide.usesAvx2()) GTEST_SKIP() << "this CPU has no AVX2: only the SSE2 build runs here";
  DepthProjector baseline = wide;
  baseline.useSse2Only();
  CameraModel distorted = f.camera;
  distorted.D = {-0.25, 0.08, 0.001, -0.0015, -0.01};
  DepthProjector wide_distorted(distorted), baseline_distorted(distorted);
  baseline_distorted.useSse2Only();
  const cv::Mat holes = withHolesAndSpeckle(f.mm, 6);
  for (const DepthImage& image : {fromMat(f.mm), fromMat(holes, 1), fromMat(metresWithNaN(holes))}) {
    for (const auto* pair : {&wide, &wide_distorted}) {
      const DepthProjector& other = pair == &wide ? baseline : baseline_distorted;
      const ProjectionResult a = pair->project(image.view(), f.pose), b = other.project(image.view(), f.pose);
      EXPECT_EQ(a.counts.valid, b.counts.valid);
      ASSERT_EQ(a.points.size(), b.points.size());
      EXPECT_EQ(0, std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(Point2)));
      EXPECT_EQ(a.footprint.bearings, b.footprint.bearings);
      EXPECT_EQ(a.footprint.near, b.footprint.near);
      EXPECT_EQ(a.footprint.far, b.footprint.far);
    }
  }
}

TEST(FloatLoop, PinholeRaysComeFromColumnAndRowTables) {
  const CameraModel cam = CameraModel::kinect(64, 48);
  const DepthProjector projector(cam);
  Eigen::Vector2d ray;
  for (int v = 0; v < cam.height; v += 7)
    for (int u = 0; u < cam.width; u += 5) {
      ASSERT_TRUE(projector.ray(u, v, ray));
      EXPECT_NEAR(ray.x(), (u - cam.cx) / cam.fx, 1e-7);
      EXPECT_NEAR(ray.y(), (v - cam.cy) / cam.fy, 1e-7);
    }
  EXPECT_FALSE(projector.ray(64, 0, ray));
  EXPECT_FALSE(projector.ray(0, -1, ray));
}

TEST(FloatLoop, OneProjectorServesSeveralThreadsAtOnce) {
  // project() is const: its per-column scratch is per thread, so concurrent frames do not mix.
  const KinectFrame f = kinectFrame();
  const DepthProjector projector(f.camera);
  const DepthImage images[] = {fromMat(f.mm), fromMat(withHolesAndSpeckle(f.mm, 8))};
  ProjectionResult alone[2];
  for (int i = 0; i < 2; ++i) projector.project(images[i].view(), f.pose, alone[i]);
  ASSERT_NE(alone[0].points.size(), alone[1].points.size());
  std::atomic<int> mismatches{0};
  auto work = [&](int i) {
    ProjectionResult r;
    for (int k = 0; k < 30; ++k) {
      projector.project(images[i].view(), f.pose, r);
      if (r.points != alone[i].points || r.footprint.far != alone[i].footprint.far) ++mismatches;
    }
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  EXPECT_EQ(mismatches.load(), 0);
}
