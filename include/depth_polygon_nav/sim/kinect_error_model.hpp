// What the Kinect makes of an ideal depth image (thesis ch. 2 and 6): depth travels as an 11-bit disparity
// d with z = 1 / (k1 d + k0), so one disparity step is |k1| z^2 metres and the error grows with z^2;
// sub-pixel matching noise is Gaussian in disparity; nothing is measured nearer than 0.5 m or beyond 6 m,
// nor on IR-absorbing (dark) or saturating (bright) surfaces. Output: 16UC1 millimetres, 0 = no return.
//
// k0, k1 are the fit of perception/kinect_disparity.hpp, which the driver converts with too; sigma 0.5
// disparity units gives about 4 cm standard deviation at 5 m, the random error reported for the sensor by
// Khoshelham & Elberink.
// Normal draws come from a table of 2^16 standard normal quantiles indexed by 16 random bits: two draws per
// generator call keep a full frame within budget, and the tails stop at 4.3 sigma, as a sensor's do.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "depth_polygon_nav/perception/kinect_disparity.hpp"
#include "depth_polygon_nav/sim/depth_renderer.hpp"

namespace depth_polygon_nav::sim {

struct KinectErrorParams {
  double min_range = 0.5;                 ///< m
  double max_range = 6.0;                 ///< m
  double k0 = KinectDisparityModel::kK0;  ///< 1/m at disparity 0
  double k1 = KinectDisparityModel::kK1;  ///< 1/m per disparity unit
  double disparity_sigma = 0.5;           ///< Gaussian noise, disparity units; 0 = quantisation only
  bool quantize = true;                   ///< round to whole disparity units (11-bit)
  void validate() const;                  ///< throws InputError
};

class KinectErrorModel {
 public:
  explicit KinectErrorModel(const KinectErrorParams& params = {});

  /// Ideal optical z (m) -> the reported depth in mm (0 = no return), drawing noise from rng.
  uint16_t measure(float z, Material material, std::mt19937& rng) const;
  /// The whole image, row-major, into out (resized).
  void apply(const IdealDepth& ideal, std::mt19937& rng, std::vector<uint16_t>& out) const;

  /// Disparity unit (raw, not quantised) of a depth, and back.
  double disparity(double z) const { return (1.0 / z - params_.k0) / params_.k1; }
  double depthOfDisparity(double d) const { return 1.0 / (params_.k1 * d + params_.k0); }
  /// One disparity step at depth z: |k1| z^2 (m).
  double quantisationStep(double z) const;
  /// Predicted standard deviation at depth z from noise and rounding: step * sqrt(sigma^2 + 1/12).
  double expectedSigma(double z) const;

  const KinectErrorParams& params() const { return params_; }

 private:
  /// `unit_noise` is a standard normal draw (used only when the pixel gets a return).
  uint16_t measureWith(float z, Material material, float unit_noise) const;

  KinectErrorParams params_;
};

}  // namespace depth_polygon_nav::sim
