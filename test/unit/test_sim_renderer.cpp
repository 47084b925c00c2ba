// The ray-cast depth renderer against closed-form depths of planes, boxes and cylinders.
#include <gtest/gtest.h>

#include <cmath>

#include "depth_polygon_nav/sim/depth_renderer.hpp"
#include "depth_polygon_nav/perception/robot_geometry.hpp"

using namespace depth_polygon_nav;
using namespace depth_polygon_nav::sim;

namespace {
constexpr double kDeg = M_PI / 180.0;

/// Optical frame at `pos` looking along world +x rotated by yaw, pitched down by `pitch`.
Eigen::Isometry3d lookAlongX(const Eigen::Vector3d& pos, double yaw = 0.0, double pitch = 0.0) {
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.translation() = pos;
  body.linear() =
      (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  return body * RobotGeometry::cameraLinkToOptical();
}

size_t idx(const IdealDepth& d, int u, int v) { return static_cast<size_t>(v) * d.width + u; }
}  // namespace

TEST(SimRenderer, FrontoParallelWallHasConstantDepth) {
  const CameraModel cam = CameraModel::kinect();
  DepthRenderer r(cam);
  // A wall 0.1 m thick whose near face is 3 m in front of a camera at 1 m height; wide and tall enough to fill
  // the view; the floor is below, so only the lower rows may hit the floor first.
  Shapes shapes{Shape::box({3.05, 0}, 0.1, 20, 0, 5)};
  IdealDepth d;
  r.render(shapes, lookAlongX({0, 0, 1.0}), d);
  for (int v = 0; v < cam.height; v += 7)
    for (int u = 0; u < cam.width; u += 11) {
      // Where the floor is nearer than the wall the floor wins: t_floor = 1 / (ray y) * fy in optical terms.
      const double ry = (v - cam.cy) / cam.fy;
      const double floor_t = ry > 0 ? 1.0 / ry : INFINITY;
      const double expected = std::min(3.0, floor_t);
      EXPECT_NEAR(d.depth[idx(d, u, v)], expected, 1e-4) << u << "," << v;
      EXPECT_EQ(d.label[idx(d, u, v)], floor_t < 3.0 ? kFloorLabel : 0);
    }
}

TEST(SimRenderer, TiltedFloorMatchesRayPlaneIntersection) {
  const CameraModel cam = CameraModel::kinect();
  DepthRenderer r(cam);
  const double h = 1.4, pitch = 35 * kDeg;
  IdealDepth d;
  r.render({}, lookAlongX({0.3, -0.2, h}, 0.4, pitch), d);
  int checked = 0;
  for (int v = 0; v < cam.height; v += 13)
    for (int u = 0; u < cam.width; u += 17) {
      // Angle of the pixel's ray below the horizon: pitch + atan of its vertical offset; the horizontal
      // component does not change the height drop per unit forward distance.
      const double y = (v - cam.cy) / cam.fy;  // optical y/z
      // Ray (x, y, 1) in the body frame of a camera pitched down: down component = sin(p) + y cos(p),
      // forward component along the optical axis = cos(p) - y sin(p) ... z-depth t satisfies t * down = h.
      const double down = std::sin(pitch) + y * std::cos(pitch);
      const double expected = down > 1e-9 ? h / down : INFINITY;
      const float got = d.depth[idx(d, u, v)];
      if (std::isinf(expected) || expected > 20.0) {
        EXPECT_TRUE(std::isinf(got));
      } else {
        EXPECT_NEAR(got, expected, 1e-4 * expected) << u << "," << v;
        ++checked;
      }
    }
  EXPECT_GT(checked, 300);
}

TEST(SimRenderer, BoxFrontFaceAndSilhouette) {
  const CameraModel cam = CameraModel::kinect();
  DepthRenderer r(cam);
  // Camera at 0.6 m height looking along +x; a box 0.4 x 0.6 x 0.5 whose front face is at x = 2.
  const Eigen::Isometry3d pose = lookAlongX({0, 0, 0.6});
  Shapes shapes{Shape::box({2.2, 0.1}, 0.4, 0.6, 0.2, 0.7)};
  IdealDepth d;
  r.render(shapes, pose, d);
  // Front face corners project to u = cx + fx * (-y) / x, v = cy + fy * (0.6 - z) / x.
  const double u_left = cam.cx + cam.fx * (-0.4) / 2.0, u_right = cam.cx + cam.fx * 0.2 / 2.0;
  const double v_top = cam.cy + cam.fy * (0.6 - 0.7) / 2.0, v_bottom = cam.cy + cam.fy * (0.6 - 0.2) / 2.0;
  int inside = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const bool in_face = u > u_left + 0.5 && u < u_right - 0.5 && v > v_top + 0.5 && v < v_bottom - 0.5;
      const bool outside = u < u_left - 1 || u > u_right + 1 || v < v_top - 1 || v > v_bottom + 1;
      // The top face is seen from above (camera at 0.6 < 0.7? no: the camera is below the top), so outside
      // the front face rectangle only floor or nothing remains.
      if (in_face) {
        EXPECT_NEAR(d.depth[idx(d, u, v)], 2.0, 1e-4);
        EXPECT_EQ(d.label[idx(d, u, v)], 0);
        ++inside;
      } else if (outside) {
        EXPECT_NE(d.label[idx(d, u, v)], 0) << u << "," << v;
      }
    }
  EXPECT_GT(inside, 1000);
}

TEST(SimRenderer, RotatedBoxCornerIsNearest) {
  DepthRenderer r(CameraModel::kinect());
  // A box turned 45 degrees presents a vertical edge at its corner; the centre column sees the edge.
  const double half = 0.3, cx = 3.0;
  Shapes shapes{Shape::box({cx, 0}, 2 * half, 2 * half, 0, 2, 45 * kDeg)};
  IdealDepth d;
  r.render(shapes, lookAlongX({0, 0, 1.0}), d);
  const int u = 320, v = 240;  // near the optical axis (cx = 319.5)
  EXPECT_NEAR(d.depth[idx(d, u, v)], cx - half * std::sqrt(2.0), 0.01);
}

TEST(SimRenderer, CylinderDepthAndTopCap) {
  const CameraModel cam = CameraModel::kinect();
  DepthRenderer r(cam);
  Shapes shapes{Shape::cylinder({2.5, 0}, 0.3, 0, 0.8)};
  IdealDepth d;
  // Looking level from 1.0 m: the axis pixel row meets nothing (above the top); rows lower see the side.
  r.render(shapes, lookAlongX({0, 0, 0.5}), d);
  const size_t centre = idx(d, 320, 240);
  EXPECT_NEAR(d.depth[centre], 2.2, 2e-3);  // u=320 is 0.5 px off axis: the side is 2.2 m away to 1e-3
  // From above, the cap: camera at 2 m looking straight down over the centre.
  Eigen::Isometry3d down = lookAlongX({2.5, 0, 2.0}, 0, 90 * kDeg);
  r.render(shapes, down, d);
  EXPECT_NEAR(d.depth[idx(d, 320, 240)], 1.2, 1e-3);
  EXPECT_EQ(d.label[idx(d, 320, 240)], 0);
}

TEST(SimRenderer, SolidsBesideAndBehindTheCameraAreHandled) {
  // A wall that passes beside the camera (it straddles the image plane) still renders where it is in view,
  // and a box behind the camera is not seen.
  const CameraModel cam = CameraModel::kinect();
  DepthRenderer r(cam);
  Shapes shapes{Shape::box({0, 1.0}, 20, 0.1, 0, 3), Shape::box({-2, 0}, 0.5, 0.5, 0, 3)};
  IdealDepth d;
  r.render(shapes, lookAlongX({0, 0, 1.0}, 0.0), d);
  // Left image border (u = 0) looks 28.5 deg to the left: it meets the wall face y = 0.95 at z = 0.95 / tan.
  const double ray_x = (0 - cam.cx) / cam.fx;  // optical x/z (negative = left)
  EXPECT_NEAR(d.depth[idx(d, 0, 200)], 0.95 / -ray_x, 1e-3);
  for (int u = 0; u < cam.width; ++u)
    for (int v = 0; v < cam.height; ++v) EXPECT_NE(d.label[idx(d, u, v)], 1);
}

TEST(SimRenderer, CullingDoesNotChangeTheImage) {
  const CameraModel cam = CameraModel::kinect();
  DepthRenderer culled(cam), brute(cam);
  brute.setCulling(false);
  Shapes shapes;
  for (int i = 0; i < 12; ++i) {
    shapes.push_back(Shape::box({1.0 + 0.4 * i, -1.5 + 0.27 * i}, 0.3, 0.5, 0.05 * i, 0.4 + 0.1 * i, 0.3 * i));
    shapes.push_back(Shape::cylinder({1.5 + 0.3 * i, 1.2 - 0.2 * i}, 0.1, 0.0, 1.0));
  }
  const Eigen::Isometry3d pose = lookAlongX({0, 0, 1.4}, 0.1, 30 * kDeg);
  IdealDepth a, b;
  culled.render(shapes, pose, a);
  brute.render(shapes, pose, b);
  ASSERT_EQ(a.depth.size(), b.depth.size());
  size_t differ = 0, hits = 0;
  for (size_t i = 0; i < a.depth.size(); ++i) {
    differ += a.depth[i] != b.depth[i] || a.label[i] != b.label[i];
    hits += a.label[i] >= 0;
  }
  EXPECT_EQ(differ, 0u);
  EXPECT_GT(hits, 10000u);
}

TEST(SimRenderer, ThesisSweepTiltSeesTheFloorFromAboutOneMetre) {
  // The documented choice for the sweep (config/scripts/thesis_sweep.yaml): reported tilt 25 deg.
  const RobotGeometry geo;
  DepthRenderer r(CameraModel::kinect());
  IdealDepth d;
  const Eigen::Isometry3d pose = geo.opticalInFootprint(0.0, 25 * kDeg);
  r.render({}, pose, d);
  double nearest = 1e9, farthest = 0;
  for (int v = 0; v < d.height; ++v) {
    const size_t i = idx(d, 320, v);
    if (d.label[i] != kFloorLabel) continue;
    const CameraModel cam = CameraModel::kinect();
    const Eigen::Vector3d ray((320 - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1);
    const Eigen::Vector3d p = pose * (ray * d.depth[i]);
    EXPECT_NEAR(p.z(), 0.0, 1e-4);
    nearest = std::min(nearest, p.x());
    farthest = std::max(farthest, p.x());
  }
  EXPECT_GT(nearest, 0.9);
  EXPECT_LT(nearest, 1.3);
  EXPECT_GT(farthest, 6.0);  // floor well beyond 3.5 m is in view
}

TEST(SimRenderer, RejectsInvalidCamera) {
  CameraModel bad;
  EXPECT_THROW(DepthRenderer{bad}, InputError);
}
