// Randomised checks of the hull promises on many noisy shapes: simple, counter-clockwise, vertices from the
// input, and every point inside or on the boundary (convex, concave, automatic alpha shape).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <set>
#include <utility>

#include "depth_polygon_nav/hull/alpha_shape.hpp"
#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/hull/convex_hull.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"

using namespace depth_polygon_nav;

namespace {

// Noisy points along a random poly-line, arc or closed outline, as a cluster of wall or furniture points.
Points2 randomShape(std::mt19937& rng, int kind) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.005 + 0.02 * u(rng));
  const int n = 50 + static_cast<int>(u(rng) * 800);
  Points2 pts;
  for (int k = 0; k < n; ++k) {
    const double t = u(rng);
    Point2 p;
    switch (kind % 3) {
      case 0: {  // L or U shaped poly-line
        const double s = 3.0 * t;
        p = s < 1 ? Point2(0, s) : (s < 2 ? Point2(s - 1, 0) : Point2(1, s - 2));
        break;
      }
      case 1: {  // arc of random extent
        const double a = t * (1.0 + 5.0 * u(rng));
        p = Point2(std::cos(a), std::sin(a));
        break;
      }
      default: {  // closed rectangle outline
        const double s = 4.0 * t;
        p = s < 1 ? Point2(s, 0) : s < 2 ? Point2(1, s - 1) : s < 3 ? Point2(3 - s, 1) : Point2(0, 4 - s);
      }
    }
    pts.push_back(p + Point2(noise(rng), noise(rng)));
  }
  return pts;
}

void expectPromises(const Points2& pts, const Points2& hull, bool contains_all, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_GE(hull.size(), 3u);
  EXPECT_TRUE(isSimplePolygon(hull));
  EXPECT_GT(signedArea2(hull), 0.0);
  std::set<std::pair<double, double>> input;
  for (const auto& p : pts) input.insert({p.x(), p.y()});
  for (const auto& v : hull) ASSERT_TRUE(input.count({v.x(), v.y()}));
  if (!contains_all) return;
  size_t outside = 0;
  for (const auto& p : pts) outside += containsPoint(hull, p, 1e-9) ? 0 : 1;
  EXPECT_EQ(outside, 0u);
}

}  // namespace

TEST(HullProperties, RandomNoisyShapes) {
  std::mt19937 rng(2024);
  for (int trial = 0; trial < 60; ++trial) {
    const Points2 pts = randomShape(rng, trial);
    const std::string tag = "trial " + std::to_string(trial);
    expectPromises(pts, convexHull(pts), true, tag + " convex");
    for (double max_edge : {0.02, 0.05, 0.2}) {
      const Points2 concave = concaveHull(pts, max_edge);
      expectPromises(pts, concave, true, tag + " concave " + std::to_string(max_edge));
      EXPECT_LE(polygonArea(concave), polygonArea(convexHull(pts)) + 1e-12);
    }
    expectPromises(pts, alphaShapeHull(pts, 0.0), true, tag + " alpha auto");
    expectPromises(pts, alphaShapeHull(pts, 0.05), false, tag + " alpha 0.05");
  }
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

// Found by fuzz_hull: points spread so wide that the carving's squared edge lengths overflow (1e300 m apart) made
// the bucket grid's index computation undefined; the concave hull is the convex hull then.
TEST(HullProperties, ConcaveHullOfPointsTooFarApartToSquareIsTheConvexHull) {
  const Points2 pts = {Point2(0, 0), Point2(1e300, 0), Point2(1e300, 1e300), Point2(0, 1e300), Point2(5e299, 1e299)};
  const Points2 hull = concaveHull(pts, 0.1);
  EXPECT_EQ(hull, convexHullWithBoundaryPoints(pts));
  EXPECT_EQ(hull.size(), 4u);
}
