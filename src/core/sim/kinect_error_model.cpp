#include "depth_polygon_nav/core/sim/kinect_error_model.hpp"

#include <cmath>

namespace depth_polygon_nav::sim {

void KinectErrorParams::validate() const {
  if (!(min_range > 0 && max_range > min_range))
    throw InputError("kinect range must satisfy 0 < min_range < max_range");
  if (!(std::isfinite(k0) && std::isfinite(k1) && k1 != 0.0)) throw InputError("kinect disparity fit k0/k1 is invalid");
  if (!(disparity_sigma >= 0 && std::isfinite(disparity_sigma)))
    throw InputError("kinect disparity_sigma must be >= 0");
  // The model must stay invertible over the range: 1/z - k0 must keep one sign in [min, max].
  const double d_near = (1.0 / min_range - k0) / k1, d_far = (1.0 / max_range - k0) / k1;
  if (!(d_near >= 0 && d_far <= 2047 && d_far > d_near))
    throw InputError("kinect range does not map onto 11-bit disparity with this k0/k1");
}

KinectErrorModel::KinectErrorModel(const KinectErrorParams& params) : params_(params) { params_.validate(); }

double KinectErrorModel::quantisationStep(double z) const { return std::abs(params_.k1) * z * z; }

double KinectErrorModel::expectedSigma(double z) const {
  const double s = params_.disparity_sigma;
  return quantisationStep(z) * std::sqrt(s * s + (params_.quantize ? 1.0 / 12.0 : 0.0));
}

uint16_t KinectErrorModel::measure(float z, Material material, std::mt19937& rng) const {
  if (material != Material::kNormal || !std::isfinite(z)) return 0;
  if (z < params_.min_range || z > params_.max_range) return 0;
  double d = disparity(z);
  if (params_.disparity_sigma > 0) {
    std::normal_distribution<double> noise(0.0, params_.disparity_sigma);
    d += noise(rng);
  }
  if (params_.quantize) d = std::round(d);
  if (d < 0 || d > 2047) return 0;
  const double zm = depthOfDisparity(d);
  if (!(zm >= params_.min_range && zm <= params_.max_range)) return 0;
  return static_cast<uint16_t>(std::lround(zm * 1000.0));
}

void KinectErrorModel::apply(const IdealDepth& ideal, std::mt19937& rng, std::vector<uint16_t>& out) const {
  out.resize(ideal.depth.size());
  for (size_t i = 0; i < ideal.depth.size(); ++i) out[i] = measure(ideal.depth[i], ideal.material[i], rng);
}

}  // namespace depth_polygon_nav::sim
