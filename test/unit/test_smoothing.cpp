#include <gtest/gtest.h>

#include <map>
#include <string>

#include <cmath>
#include <random>

#include "depth_polygon_nav/polygon/polygon_ops.hpp"
#include "depth_polygon_nav/polygon/smoothing.hpp"

using namespace depth_polygon_nav;
using Settings = std::map<std::string, std::string>;

namespace {
// A square with extra vertices along its edges, slightly off the line, and a few near-duplicates.
Points2 noisySquare(std::mt19937& rng, int per_edge, double jitter) {
  std::uniform_real_distribution<double> u(-jitter, jitter);
  const Point2 corners[4] = {Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)};
  Points2 ring;
  for (int e = 0; e < 4; ++e) {
    const Point2 a = corners[e], b = corners[(e + 1) % 4];
    const Point2 normal(-(b - a).y(), (b - a).x());
    ring.push_back(a);
    for (int k = 1; k < per_edge; ++k) ring.push_back(a + (b - a) * k / per_edge + normal * u(rng));
  }
  return ring;
}

// Random simple polygon: a star-shaped ring of random radii (simple by construction).
Points2 randomStar(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> r(0.3, 1.0);
  Points2 ring;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    ring.push_back(r(rng) * Point2(std::cos(a), std::sin(a)));
  }
  return ring;
}
}  // namespace

TEST(Smoothing, DropsNearlyCollinearVertices) {
  std::mt19937 rng(1);
  const Points2 ring = noisySquare(rng, 20, 0.001);
  SmoothingParams p;
  p.collinear_tolerance = 0.005;
  const Points2 out = smoothPolygon(ring, p);
  EXPECT_EQ(out.size(), 4u);
  EXPECT_NEAR(polygonArea(out), 1.0, 1e-9);
  EXPECT_GT(signedArea2(out), 0.0);
}

TEST(Smoothing, KeepsCornersAboveTolerance) {
  const Points2 notch{Point2(0, 0), Point2(2, 0), Point2(2, 1), Point2(1, 0.9), Point2(0, 1)};
  SmoothingParams p;
  p.collinear_tolerance = 0.05;  // the notch vertex is 0.1 off the line
  EXPECT_EQ(smoothPolygon(notch, p).size(), 5u);
  p.collinear_tolerance = 0.2;
  EXPECT_EQ(smoothPolygon(notch, p).size(), 4u);
}

TEST(Smoothing, DropsCloseVertices) {
  Points2 ring{Point2(0, 0), Point2(0.001, 0.0005), Point2(1, 0), Point2(1, 1), Point2(0.999, 1.002), Point2(0, 1)};
  SmoothingParams p;
  p.collinear_tolerance = 0.0;
  p.min_vertex_distance = 0.01;
  const Points2 out = smoothPolygon(ring, p);
  EXPECT_EQ(out.size(), 4u);
  for (size_t i = 0; i < out.size(); ++i) EXPECT_GE((out[i] - out[(i + 1) % out.size()]).norm(), 0.01);
}

TEST(Smoothing, DouglasPeuckerReducesAndStaysSimple) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 30; ++trial) {
    const Points2 ring = randomStar(rng, 60 + trial * 5);
    ASSERT_TRUE(isSimplePolygon(ring));
    SmoothingParams p;
    p.collinear_tolerance = 0.02;
    p.min_vertex_distance = 0.05;
    p.douglas_peucker_tolerance = 0.1;
    const Points2 out = smoothPolygon(ring, p);
    EXPECT_GE(out.size(), 3u);
    EXPECT_LT(out.size(), ring.size());
    EXPECT_TRUE(isSimplePolygon(out)) << "trial " << trial;
    EXPECT_GT(signedArea2(out), 0.0);
  }
}

TEST(Smoothing, NeverBelowThreeVerticesAndSmallInputUnchanged) {
  SmoothingParams p;
  p.min_vertex_distance = 10.0;
  p.collinear_tolerance = 10.0;
  p.douglas_peucker_tolerance = 10.0;
  const Points2 square{Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1)};
  EXPECT_EQ(smoothPolygon(square, p).size(), 3u);
  const Points2 tri{Point2(0, 0), Point2(1, 0), Point2(0, 1)};
  EXPECT_EQ(smoothPolygon(tri, p), tri);
  const Points2 seg{Point2(0, 0), Point2(1, 0)};
  EXPECT_EQ(smoothPolygon(seg, p), seg);
  EXPECT_TRUE(smoothPolygon(Points2{}, p).empty());
}

TEST(Smoothing, RefusesRemovalThatWouldCrossAnEdge) {
  // Removing vertex 2 (nearly collinear with 1 and 3) would make edge 1-3 cut through the spike at 5.
  const Points2 ring{Point2(0, 0), Point2(4, 0), Point2(4, 2), Point2(3.5, 4), Point2(0, 4), Point2(3.9, 2.0)};
  ASSERT_TRUE(isSimplePolygon(ring));
  SmoothingParams p;
  p.min_vertex_distance = 0.0;
  p.collinear_tolerance = 0.5;
  const Points2 out = smoothPolygon(ring, p);
  EXPECT_EQ(out.size(), ring.size());
  EXPECT_TRUE(isSimplePolygon(out));
}

TEST(Smoothing, ParametersValidated) {
  MapParameterSource bad(Settings{{"collinear_tolerance", "-1"}});
  EXPECT_THROW(SmoothingParams::from(bad), ParameterError);
  MapParameterSource good(Settings{{"douglas_peucker_tolerance", "0.02"}});
  EXPECT_DOUBLE_EQ(SmoothingParams::from(good).douglas_peucker_tolerance, 0.02);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
