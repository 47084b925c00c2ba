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
  for (double d : D)
    if (!std::isfinite(d)) throw InputError("camera distortion coefficient is not finite");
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
