// Structured-light shadows: a pole in front of a wall leaves a band without depth on its left in the image,
// as wide as the projector baseline predicts, and nothing on its right.
#include <gtest/gtest.h>

#include <cmath>

#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "depth_polygon_nav/sim/projector_shadow.hpp"
#include "depth_polygon_nav/sim/simulator.hpp"

using namespace depth_polygon_nav;
using namespace depth_polygon_nav::sim;

namespace {
Eigen::Isometry3d levelCamera(double height) {
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.translation() = Eigen::Vector3d(0, 0, height);
  return body * RobotGeometry::cameraLinkToOptical();
}
}  // namespace

TEST(SimProjectorShadow, BandLeftOfAPoleMatchesTheBaseline) {
  const CameraModel cam = CameraModel::kinect();
  DepthRenderer r(cam);
  const double baseline = 0.075, z_pole = 1.5, z_wall = 3.0;
  // Pole 5 cm wide centred on the optical axis; the wall behind it. World +y is image left.
  Shapes shapes{Shape::box({z_pole + 0.025, 0.0}, 0.05, 0.05, 0, 3), Shape::box({z_wall + 0.05, 0}, 0.1, 20, 0, 3)};
  const Eigen::Isometry3d pose = levelCamera(1.0);
  IdealDepth view, projector;
  r.render(shapes, pose, view);
  r.render(shapes, projectorPose(pose, baseline), projector);
  const size_t n = applyProjectorShadow(view, projector, cam, baseline);
  EXPECT_GT(n, 0u);
  const int v = 200;  // a row above the floor's reach at this distance
  int left_band = 0, right_band = 0, pole_left = -1, pole_right = -1;
  for (int u = 0; u < cam.width; ++u) {
    const int label = view.label[static_cast<size_t>(v) * cam.width + u];
    if (label == 0) {
      if (pole_left < 0) pole_left = u;
      pole_right = u;
    }
  }
  ASSERT_GE(pole_left, 0);
  for (int u = 0; u < cam.width; ++u) {
    if (view.label[static_cast<size_t>(v) * cam.width + u] != kNoHitLabel) continue;
    if (u < pole_left) ++left_band;
    if (u > pole_right) ++right_band;
  }
  const double expected = cam.fx * baseline * (1 / z_pole - 1 / z_wall);  // about 14.7 px
  EXPECT_NEAR(left_band, expected, 1.5);
  EXPECT_EQ(right_band, 0);
}

TEST(SimProjectorShadow, SimulatorFramesLoseTheShadowedPixelsOnly) {
  // With the baseline set to 0 the same frame has no shadow; the shadowed pixels are a small share.
  Scene scene;
  scene.objects = {SceneObject::single("pole", {1.5, 0}, Shape::box({0, 0}, 0.05, 0.05, 0, 3)),
                   SceneObject::single("wall", {3.05, 0}, Shape::box({0, 0}, 0.1, 20, 0, 3))};
  SimulatorConfig with, without;
  without.projector_baseline = 0.0;
  Simulator a(scene, with, Pose2{}, 0, 0.2), b(scene, without, Pose2{}, 0, 0.2);
  std::vector<uint16_t> ma, mb;
  a.renderDepth(ma);
  b.renderDepth(mb);
  size_t lost = 0, gained = 0;
  for (size_t i = 0; i < ma.size(); ++i) {
    lost += ma[i] == 0 && mb[i] != 0;
    gained += ma[i] != 0 && mb[i] == 0;
  }
  EXPECT_GT(lost, 1000u);
  EXPECT_LT(lost, ma.size() / 20);
  EXPECT_EQ(gained, 0u);
}
