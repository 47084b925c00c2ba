// The Kinect's 11-bit disparity and depth: z = 1 / (k1 d + k0) metres (thesis ch. 2), with the widely used
// OpenKinect fit of raw disparity to metres. The driver converts with it when the device or recording has no
// registration data for libfreenect's own millimetre mode; the simulator uses it in both directions
// (noise model and fakenect recordings), so a simulated recording played back gives the simulated depth.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace depth_polygon_nav {

struct KinectDisparityModel {
  static constexpr double kK0 = 3.3309495161;         ///< 1/m at disparity 0
  static constexpr double kK1 = -0.0030711016;        ///< 1/m per disparity unit
  static constexpr uint16_t kNoReturn = 2047;         ///< the disparity a pixel without a return reports
  static constexpr uint16_t kMaxMillimetres = 10000;  ///< farther than this is no return (libfreenect's MM limit)
};

/// Disparity <-> millimetres through a table over all 2048 disparities (0 mm = no return).
class KinectDisparity {
 public:
  KinectDisparity(double k0 = KinectDisparityModel::kK0, double k1 = KinectDisparityModel::kK1);

  /// Depth in whole mm of a raw disparity; 0 for 2047, anything above 11 bits, and disparities whose depth
  /// is not positive or beyond kMaxMillimetres.
  uint16_t millimetres(uint16_t disparity) const { return disparity < table_.size() ? table_[disparity] : 0; }
  /// A whole frame; `out` may not alias `in`.
  void toMillimetres(const uint16_t* in, uint16_t* out, size_t n) const;

  /// The disparity whose depth is nearest `mm` (so millimetres(disparity(m)) == m for every m the table
  /// holds); kNoReturn for 0 and for depths outside the table's range.
  uint16_t disparity(uint16_t mm) const;

  /// Depth in metres of a (possibly fractional) disparity, without the table.
  double metres(double disparity) const { return 1.0 / (k1_ * disparity + k0_); }

  /// Nearest and farthest depth (mm) the table holds.
  uint16_t nearestMillimetres() const { return near_mm_; }
  uint16_t farthestMillimetres() const { return far_mm_; }

 private:
  double k0_, k1_;
  std::vector<uint16_t> table_;
  // Disparities with a depth, ordered by depth, for the inverse lookup.
  std::vector<uint16_t> by_depth_;
  uint16_t near_mm_ = 0, far_mm_ = 0;
};

}  // namespace depth_polygon_nav
