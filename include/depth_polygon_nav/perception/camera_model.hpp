// Pinhole camera intrinsics as ROS's CameraInfo carries them (K, D, size), without ROS.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

struct CameraModel {
  int width = 0;
  int height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  /// "plumb_bob" (k1, k2, t1, t2, k3) or "rational_polynomial" (k1 k2 t1 t2 k3 k4 k5 k6); empty D = none.
  std::string distortion_model = "plumb_bob";
  std::vector<double> D;

  /// Coefficients beyond this are no lens: refused rather than inverted into nonsense rays.
  static constexpr double kMaxDistortionCoefficient = 1e3;

  bool distorted() const;
  /// Throws InputError for a zero or non-finite focal length, a non-positive size, an unknown model,
  /// a distortion coefficient beyond kMaxDistortionCoefficient.
  void validate() const;
  /// Pixel (u, v) of the normalized ray (x/z, y/z), through the distortion model (as OpenCV applies it).
  Eigen::Vector2d pixel(const Eigen::Vector2d& ray) const;

  /// Same size, K and distortion: a projector built for one serves the other.
  bool sameIntrinsics(const CameraModel& o) const {
    return width == o.width && height == o.height && fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy &&
           distortion_model == o.distortion_model && D == o.D;
  }

  /// The Kinect depth camera the thesis used: 640x480 with a 57 x 43 degree field of view.
  static CameraModel kinect(int width = 640, int height = 480, double hfov_deg = 57.0, double vfov_deg = 43.0);
};

}  // namespace depth_polygon_nav
