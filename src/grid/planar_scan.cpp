#include "depth_polygon_nav/grid/planar_scan.hpp"

#include <string>

#include "depth_polygon_nav/perception/camera_model.hpp"

namespace depth_polygon_nav {

void PlanarScan::validate() const {
  if (!std::isfinite(angle_min)) throw InputError("scan angle_min is not finite");
  if (!std::isfinite(angle_increment) || angle_increment == 0.0)
    throw InputError("scan angle_increment " + std::to_string(angle_increment) + " is zero or not finite");
  if (!std::isfinite(range_min) || range_min < 0.0) throw InputError("scan range_min is negative or not finite");
  if (!std::isfinite(range_max) || !(range_max > range_min))
    throw InputError("scan range_max " + std::to_string(range_max) + " is not finite or not above range_min " +
                     std::to_string(range_min));
}

Points2 scanHits(const PlanarScan& scan, const ScanPose& pose) {
  Points2 out;
  out.reserve(scan.ranges.size());
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!(r >= scan.range_min && r < scan.range_max)) continue;  // NaN and +-inf fail too
    const double a = pose.bearing(scan.angle(i));
    out.push_back(pose.origin + r * Point2(std::cos(a), std::sin(a)));
  }
  return out;
}

}  // namespace depth_polygon_nav
