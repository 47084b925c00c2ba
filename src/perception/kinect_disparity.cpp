#include "depth_polygon_nav/perception/kinect_disparity.hpp"

#include <algorithm>
#include <cmath>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

KinectDisparity::KinectDisparity(double k0, double k1) : k0_(k0), k1_(k1), table_(2048, 0) {
  if (!(std::isfinite(k0) && std::isfinite(k1) && k1 != 0.0))
    throw ParameterError("kinect disparity fit k0/k1 is invalid");
  for (uint16_t d = 0; d < KinectDisparityModel::kNoReturn; ++d) {
    const double z_mm = 1000.0 * metres(d);
    if (!(z_mm > 0.5 && z_mm <= KinectDisparityModel::kMaxMillimetres)) continue;
    table_[d] = static_cast<uint16_t>(std::lround(z_mm));
    by_depth_.push_back(d);
  }
  if (by_depth_.empty()) throw ParameterError("kinect disparity fit k0/k1 maps no disparity onto a depth");
  std::stable_sort(by_depth_.begin(), by_depth_.end(),
                   [this](uint16_t a, uint16_t b) { return table_[a] < table_[b]; });
  near_mm_ = table_[by_depth_.front()];
  far_mm_ = table_[by_depth_.back()];
}

void KinectDisparity::toMillimetres(const uint16_t* in, uint16_t* out, size_t n) const {
  for (size_t i = 0; i < n; ++i) out[i] = millimetres(in[i]);
}

uint16_t KinectDisparity::disparity(uint16_t mm) const {
  if (mm == 0 || mm + 1 < near_mm_ || mm > far_mm_ + 1) return KinectDisparityModel::kNoReturn;
  // First disparity at or beyond mm by depth, then the nearer of it and its predecessor.
  auto it = std::lower_bound(by_depth_.begin(), by_depth_.end(), mm,
                             [this](uint16_t d, uint16_t value) { return table_[d] < value; });
  if (it == by_depth_.end()) return by_depth_.back();
  if (it == by_depth_.begin()) return *it;
  const uint16_t above = *it, below = *(it - 1);
  return (table_[above] - mm) <= (mm - table_[below]) ? above : below;
}

}  // namespace depth_polygon_nav
