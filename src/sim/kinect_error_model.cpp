#include "depth_polygon_nav/sim/kinect_error_model.hpp"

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

namespace {
/// Standard normal quantiles at (k + 0.5) / 2^16, by bisection on the CDF (built once).
const std::vector<float>& normalTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(1 << 16);
    for (size_t k = 0; k < t.size(); ++k) {
      const double p = (static_cast<double>(k) + 0.5) / static_cast<double>(t.size());
      double lo = -10, hi = 10;
      for (int it = 0; it < 60; ++it) {
        const double mid = (lo + hi) / 2;
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      t[k] = static_cast<float>((lo + hi) / 2);
    }
    return t;
  }();
  return table;
}
}  // namespace

uint16_t KinectErrorModel::measure(float z, Material material, std::mt19937& rng) const {
  return measureWith(z, material, normalTable()[rng() & 0xffffu]);
}

uint16_t KinectErrorModel::measureWith(float z, Material material, float unit_noise) const {
  if (material != Material::kNormal || !std::isfinite(z)) return 0;
  if (z < params_.min_range || z > params_.max_range) return 0;
  // Single precision is ample here: disparity values are below 2048 and the output is whole millimetres.
  float d = (1.0f / z - static_cast<float>(params_.k0)) / static_cast<float>(params_.k1);
  d += static_cast<float>(params_.disparity_sigma) * unit_noise;
  if (params_.quantize) d = std::nearbyint(d);
  if (d < 0.0f || d > 2047.0f) return 0;
  const float zm = 1.0f / (static_cast<float>(params_.k1) * d + static_cast<float>(params_.k0));
  if (!(zm >= params_.min_range && zm <= params_.max_range)) return 0;
  return static_cast<uint16_t>(zm * 1000.0f + 0.5f);
}

void KinectErrorModel::apply(const IdealDepth& ideal, std::mt19937& rng, std::vector<uint16_t>& out) const {
  const std::vector<float>& table = normalTable();
  uint32_t bits = 0;
  bool have_half = false;  // the upper 16 bits of the last draw are still unused
  out.resize(ideal.depth.size());
  for (size_t i = 0; i < ideal.depth.size(); ++i) {
    const float z = ideal.depth[i];
    if (ideal.material[i] != Material::kNormal || !(z >= params_.min_range && z <= params_.max_range)) {
      out[i] = 0;
      continue;
    }
    float unit;
    if (have_half) {
      unit = table[bits >> 16];
    } else {
      bits = static_cast<uint32_t>(rng());
      unit = table[bits & 0xffffu];
    }
    have_half = !have_half;
    out[i] = measureWith(z, ideal.material[i], unit);
  }
}

}  // namespace depth_polygon_nav::sim
