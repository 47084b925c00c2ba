#include "depth_polygon_nav/perception/camera_model.hpp"

#include <cmath>

namespace depth_polygon_nav {

bool CameraModel::distorted() const {
  for (double d : D)
    if (d != 0.0) return true;
  return false;
}

void CameraModel::validate() const {
  if (width <= 0 || height <= 0)
    throw InputError("camera size " + std::to_string(width) + "x" + std::to_string(height) + " is not positive");
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx != 0.0 && fy != 0.0))
    throw InputError("camera focal length is zero or not finite (K[0]=" + std::to_string(fx) +
                     ", K[4]=" + std::to_string(fy) + ")");
  if (!(std::isfinite(cx) && std::isfinite(cy))) throw InputError("camera principal point is not finite");
  for (size_t i = 0; i < D.size(); ++i)
    if (!(std::abs(D[i]) <= kMaxDistortionCoefficient))
      throw InputError("camera distortion coefficient D[" + std::to_string(i) + "]=" + std::to_string(D[i]) +
                       " is not finite or beyond " + std::to_string(kMaxDistortionCoefficient));
  if (distorted()) {
    if (distortion_model == "plumb_bob") {
      if (D.size() != 5 && D.size() != 4)
        throw InputError("plumb_bob distortion needs 5 coefficients, got " + std::to_string(D.size()));
    } else if (distortion_model == "rational_polynomial") {
      if (D.size() != 8)
        throw InputError("rational_polynomial distortion needs 8 coefficients, got " + std::to_string(D.size()));
    } else {
      throw InputError("unsupported distortion model '" + distortion_model + "'");
    }
  }
}

Eigen::Vector2d CameraModel::pixel(const Eigen::Vector2d& ray) const {
  const double x = ray.x(), y = ray.y();
  double xd = x, yd = y;
  if (distorted()) {
    auto k = [&](size_t i) { return i < D.size() ? D[i] : 0.0; };  // k1 k2 p1 p2 k3 k4 k5 k6
    const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
    const double radial = (1 + k(0) * r2 + k(1) * r4 + k(4) * r6) / (1 + k(5) * r2 + k(6) * r4 + k(7) * r6);
    xd = x * radial + 2 * k(2) * x * y + k(3) * (r2 + 2 * x * x);
    yd = y * radial + k(2) * (r2 + 2 * y * y) + 2 * k(3) * x * y;
  }
  return Eigen::Vector2d(fx * xd + cx, fy * yd + cy);
}

CameraModel CameraModel::kinect(int width, int height, double hfov_deg, double vfov_deg) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  CameraModel c;
  c.width = width;
  c.height = height;
  c.cx = (width - 1) / 2.0;
  c.cy = (height - 1) / 2.0;
  c.fx = (width / 2.0) / std::tan(hfov_deg * kDeg / 2.0);
  c.fy = (height / 2.0) / std::tan(vfov_deg * kDeg / 2.0);
  return c;
}

}  // namespace depth_polygon_nav
