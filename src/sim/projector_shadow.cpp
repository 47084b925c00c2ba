#include "depth_polygon_nav/sim/projector_shadow.hpp"

#include <cmath>
#include <limits>

namespace depth_polygon_nav::sim {

Eigen::Isometry3d projectorPose(const Eigen::Isometry3d& world_T_optical, double baseline) {
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(baseline, 0, 0);
  return world_T_optical * shift;
}

size_t applyProjectorShadow(IdealDepth& view, const IdealDepth& projector_view, const CameraModel& camera,
                            double baseline) {
  const float fx = static_cast<float>(camera.fx), fy = static_cast<float>(camera.fy);
  const float cx = static_cast<float>(camera.cx), cy = static_cast<float>(camera.cy);
  const float b = static_cast<float>(baseline);
  size_t shadowed = 0;
  for (int v = 0; v < view.height; ++v) {
    const float ry = (static_cast<float>(v) - cy) / fy;
    for (int u = 0; u < view.width; ++u) {
      const size_t i = static_cast<size_t>(v) * view.width + u;
      const float z = view.depth[i];
      if (!std::isfinite(z)) continue;
      // The same point in the projector frame (axes parallel, shifted by b along x): same z and y.
      const float x = (static_cast<float>(u) - cx) / fx * z - b;
      const int pu = static_cast<int>(std::lround(fx * x / z + cx));
      const int pv = static_cast<int>(std::lround(ry * fy + cy));
      if (pu < 0 || pu >= projector_view.width || pv < 0 || pv >= projector_view.height) continue;
      const float lit = projector_view.depth[static_cast<size_t>(pv) * projector_view.width + pu];
      // Something nearer than the point on the projector's ray: the point lies in its shadow. The margin
      // absorbs the one-pixel rounding on slanted surfaces.
      if (lit < z - (0.01f + 0.02f * z)) {
        view.depth[i] = std::numeric_limits<float>::infinity();
        view.label[i] = kNoHitLabel;
        ++shadowed;
      }
    }
  }
  return shadowed;
}

}  // namespace depth_polygon_nav::sim
