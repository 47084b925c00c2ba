// The Kinect error model: disparity quantisation, z^2 noise growth, range limits, dropouts, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "depth_polygon_nav/sim/kinect_error_model.hpp"

using namespace depth_polygon_nav;
using namespace depth_polygon_nav::sim;

TEST(SimKinectNoise, StandardDeviationGrowsWithDepthSquaredAsModelled) {
  KinectErrorModel m;
  std::mt19937 rng(7);
  double previous = 0;
  for (float z : {1.0f, 2.0f, 3.0f, 4.0f, 5.0f}) {
    // Sample depths slightly apart so the rounding phase is averaged as over a real surface.
    double s = 0, s2 = 0;
    const int n = 40000;
    for (int i = 0; i < n; ++i) {
      const float zi = z + 0.05f * (static_cast<float>(i % 100) / 100.0f);
      const double e = m.measure(zi, Material::kNormal, rng) / 1000.0 - zi;
      s += e;
      s2 += e * e;
    }
    const double mean = s / n, sigma = std::sqrt(s2 / n - mean * mean);
    const double expected = m.expectedSigma(z + 0.025);
    EXPECT_NEAR(sigma, expected, 0.1 * expected) << "z=" << z;
    EXPECT_LT(std::abs(mean), 0.02 * expected + 0.0015) << "z=" << z;  // unbiased up to mm rounding
    EXPECT_GT(sigma, previous);
    previous = sigma;
  }
  // About 4 cm at 5 m, a few mm at 1 m (the model's calibration target).
  EXPECT_NEAR(m.expectedSigma(5.0), 0.04, 0.01);
  EXPECT_LT(m.expectedSigma(1.0), 0.003);
}

TEST(SimKinectNoise, WithoutNoiseDepthsLieOnTheDisparityLattice) {
  KinectErrorParams p;
  p.disparity_sigma = 0.0;
  KinectErrorModel m(p);
  std::mt19937 rng(1);
  std::set<uint16_t> values;
  for (int i = 0; i < 2000; ++i) {
    const float z = 3.0f + 0.1f * i / 2000.0f;  // 10 cm at 3 m: about 10 mm / 28 mm-steps -> 4-5 values
    const uint16_t mm = m.measure(z, Material::kNormal, rng);
    values.insert(mm);
    const double d = std::round(m.disparity(z));
    EXPECT_EQ(mm, static_cast<uint16_t>(std::lround(m.depthOfDisparity(d) * 1000)));
    EXPECT_LE(std::abs(mm / 1000.0 - z), m.quantisationStep(z) / 2 + 0.002);
  }
  EXPECT_GE(values.size(), 3u);
  EXPECT_LE(values.size(), 6u);
  EXPECT_NEAR(m.quantisationStep(3.0), 0.0276, 0.001);
}

TEST(SimKinectNoise, RangeLimitsAndMaterialsGiveNoReturn) {
  KinectErrorModel m;
  std::mt19937 rng(3);
  EXPECT_EQ(m.measure(0.45f, Material::kNormal, rng), 0);
  EXPECT_EQ(m.measure(6.5f, Material::kNormal, rng), 0);
  EXPECT_EQ(m.measure(INFINITY, Material::kNormal, rng), 0);
  EXPECT_EQ(m.measure(NAN, Material::kNormal, rng), 0);
  EXPECT_EQ(m.measure(2.0f, Material::kDark, rng), 0);
  EXPECT_EQ(m.measure(2.0f, Material::kBright, rng), 0);
  EXPECT_GT(m.measure(0.6f, Material::kNormal, rng), 0);
  EXPECT_GT(m.measure(5.5f, Material::kNormal, rng), 0);
}

TEST(SimKinectNoise, SameSeedSameImage) {
  KinectErrorModel m;
  IdealDepth ideal;
  ideal.width = 64;
  ideal.height = 48;
  for (int i = 0; i < 64 * 48; ++i) {
    ideal.depth.push_back(1.0f + 0.001f * i);
    ideal.material.push_back(Material::kNormal);
    ideal.label.push_back(0);
  }
  std::mt19937 a(11), b(11), c(12);
  std::vector<uint16_t> ia, ib, ic;
  m.apply(ideal, a, ia);
  m.apply(ideal, b, ib);
  m.apply(ideal, c, ic);
  EXPECT_EQ(ia, ib);
  EXPECT_NE(ia, ic);
}

TEST(SimKinectNoise, RejectsParametersOutsideElevenBits) {
  KinectErrorParams p;
  p.min_range = 0.2;  // nearer than disparity 0 of the fit
  EXPECT_THROW(KinectErrorModel{p}, InputError);
  p = KinectErrorParams{};
  p.disparity_sigma = -1;
  EXPECT_THROW(KinectErrorModel{p}, InputError);
}
