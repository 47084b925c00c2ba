#include <gtest/gtest.h>

#include <cmath>

#include "depth_polygon_nav/sim/polygon_iou.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"

using namespace depth_polygon_nav;

namespace {
Polygon square(double x, double y, double side) {
  return Polygon{-1, {Point2(x, y), Point2(x + side, y), Point2(x + side, y + side), Point2(x, y + side)}};
}
Polygon disc(const Point2& c, double r, int n) {
  Polygon p;
  for (int k = 0; k < n; ++k)
    p.vertices.push_back(c + r * Point2(std::cos(2 * M_PI * k / n), std::sin(2 * M_PI * k / n)));
  return p;
}
}  // namespace

TEST(PolygonIoU, OffsetSquares) {
  const AreaScore s = scoreAreas({square(0, 0, 1)}, {square(0.5, 0, 1)}, 0.01);
  EXPECT_NEAR(s.intersection_area, 0.5, 1e-9);
  EXPECT_NEAR(s.union_area, 1.5, 1e-9);
  EXPECT_NEAR(s.iou, 1.0 / 3.0, 1e-9);
  EXPECT_NEAR(s.predicted_area, 1.0, 1e-9);
}

TEST(PolygonIoU, IdenticalDisjointAndEmpty) {
  EXPECT_NEAR(scoreAreas({square(0, 0, 1)}, {square(0, 0, 1)}).iou, 1.0, 1e-9);
  EXPECT_NEAR(scoreAreas({square(0, 0, 1)}, {square(3, 3, 1)}).iou, 0.0, 1e-12);
  EXPECT_EQ(scoreAreas({}, {}).iou, 1.0);
  EXPECT_EQ(scoreAreas({}, {square(0, 0, 1)}).iou, 0.0);
  EXPECT_THROW(scoreAreas({}, {}, 0.0), InputError);
}

TEST(PolygonIoU, OverlapsWithinASetCountOnceAndOrientationDoesNotMatter) {
  Polygon cw = square(0, 0, 1);
  std::reverse(cw.vertices.begin(), cw.vertices.end());
  const AreaScore s = scoreAreas({cw, square(0.5, 0.5, 1)}, {square(0, 0, 1.5)}, 0.001);
  EXPECT_NEAR(s.predicted_area, 1.75, 1e-6);
  EXPECT_NEAR(s.iou, 1.75 / 2.25, 1e-6);
}

TEST(PolygonIoU, DiscInSquareMatchesAnalyticAreas) {
  const Polygon d = disc(Point2(0.5, 0.5), 0.4, 256);
  const double disc_area = polygonArea(d.vertices);
  const AreaScore s = scoreAreas({d}, {square(0, 0, 1)}, 0.002);
  EXPECT_NEAR(s.intersection_area, disc_area, 1e-4);
  EXPECT_NEAR(s.iou, disc_area, 1e-4);
  // Triangle against its bounding box: IoU 1/2.
  const Polygon tri{-1, {Point2(0, 0), Point2(2, 0), Point2(0, 2)}};
  EXPECT_NEAR(scoreAreas({tri}, {square(0, 0, 2)}, 0.001).iou, 0.5, 1e-5);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
