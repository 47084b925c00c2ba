// Distance functions against dense sampling, and the PathChecker on hand-made paths.
#include <gtest/gtest.h>

#include <random>

#include "depth_polygon_nav/planning/distance.hpp"
#include "depth_polygon_nav/planning/path_checker.hpp"

using namespace depth_polygon_nav;

namespace {

double sampledArcSegment(const ArcSpan& arc, const Point2& a, const Point2& b) {
  double d = 1e300;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) d = std::min(d, pointSegmentDistance(arc.pointAt(arc.sweep * i / n), a, b));
  return d;
}

Polygon square(double x0, double y0, double x1, double y1, int id = 0) {
  return Polygon{id, {Point2(x0, y0), Point2(x1, y0), Point2(x1, y1), Point2(x0, y1)}};
}

}  // namespace

TEST(Distance, PointSegment) {
  EXPECT_DOUBLE_EQ(pointSegmentDistance(Point2(0, 1), Point2(-1, 0), Point2(1, 0)), 1.0);
  EXPECT_DOUBLE_EQ(pointSegmentDistance(Point2(3, 4), Point2(0, 0), Point2(0, 0)), 5.0);
  EXPECT_DOUBLE_EQ(pointSegmentDistance(Point2(2, 1), Point2(-1, 0), Point2(1, 0)), std::sqrt(2.0));
}

TEST(Distance, SegmentSegment) {
  EXPECT_DOUBLE_EQ(segmentSegmentDistance(Point2(0, 0), Point2(2, 2), Point2(0, 2), Point2(2, 0)), 0.0);
  EXPECT_DOUBLE_EQ(segmentSegmentDistance(Point2(0, 0), Point2(1, 0), Point2(0, 1), Point2(1, 1)), 1.0);
  // Touching at an end point counts as intersecting.
  EXPECT_DOUBLE_EQ(segmentSegmentDistance(Point2(0, 0), Point2(1, 0), Point2(1, 0), Point2(1, 1)), 0.0);
  // Collinear, disjoint.
  EXPECT_DOUBLE_EQ(segmentSegmentDistance(Point2(0, 0), Point2(1, 0), Point2(2, 0), Point2(3, 0)), 1.0);
}

TEST(Distance, ArcSegmentMatchesSampling) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0), ang(-M_PI, M_PI), sw(0.0, 2.0 * M_PI), rad(0.05, 1.5);
  for (int k = 0; k < 400; ++k) {
    ArcSpan arc{Point2(u(rng), u(rng)), rad(rng), ang(rng), sw(rng), k % 2 == 0};
    const Point2 a(u(rng), u(rng)), b(u(rng), u(rng));
    const double exact = arcSegmentDistance(arc, a, b);
    const double sampled = sampledArcSegment(arc, a, b);
    // Sampling can only overestimate, by at most half a sample spacing times the slope (<= 1).
    EXPECT_LE(exact, sampled + 1e-12) << k;
    EXPECT_GE(exact, sampled - arc.radius * arc.sweep / 20000.0 - 1e-9) << k;
  }
}

TEST(Distance, PointArc) {
  ArcSpan arc{Point2(0, 0), 1.0, 0.0, M_PI / 2, true};  // from (1,0) ccw to (0,1)
  EXPECT_NEAR(pointArcDistance(Point2(2, 2), arc), std::sqrt(8.0) - 1.0, 1e-12);
  EXPECT_NEAR(pointArcDistance(Point2(0, -1), arc), std::sqrt(2.0), 1e-12);  // nearest is the end (1,0)
  ArcSpan cw{Point2(0, 0), 1.0, 0.0, M_PI / 2, false};                       // from (1,0) cw to (0,-1)
  EXPECT_NEAR(pointArcDistance(Point2(0, -3), cw), 2.0, 1e-12);
}

TEST(Distance, PointInPolygonEitherOrientation) {
  Polygon sq = square(0, 0, 1, 1);
  EXPECT_TRUE(pointInPolygon(Point2(0.5, 0.5), sq.vertices));
  std::reverse(sq.vertices.begin(), sq.vertices.end());
  EXPECT_TRUE(pointInPolygon(Point2(0.5, 0.5), sq.vertices));
  EXPECT_FALSE(pointInPolygon(Point2(1.5, 0.5), sq.vertices));
  EXPECT_FALSE(pointInPolygon(Point2(0.5, 0.5), Points2{Point2(0, 0), Point2(1, 1)}));
}

TEST(PathChecker, SegmentThroughSquareIsRejected) {
  PathChecker checker({square(1, -1, 2, 1)});
  Path p;
  p.addSegment(Point2(0, 0), Point2(3, 0));
  auto r = checker.check(p, Point2(0, 0), Point2(3, 0), 0.0);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.clearance, 0.0);
}

TEST(PathChecker, DiagonalOfSquareWithZeroRadiusIsInside) {
  // Touches the boundary only at the two corners: distance 0 everywhere, but the middle is inside.
  PathChecker checker({square(0, 0, 1, 1)});
  Path p;
  p.addSegment(Point2(0, 0), Point2(1, 1));
  EXPECT_FALSE(checker.check(p, Point2(0, 0), Point2(1, 1), 0.0).valid);
  // Through two corners of the square from outside: enters between them.
  Path q;
  q.addSegment(Point2(-1, -1), Point2(2, 2));
  EXPECT_FALSE(checker.check(q, Point2(-1, -1), Point2(2, 2), 0.0).valid);
}

TEST(PathChecker, AlongAnEdgeWithZeroRadiusIsFree) {
  PathChecker checker({square(0, 0, 1, 1)});
  Path p;
  p.addSegment(Point2(-1, 0), Point2(2, 0));
  auto r = checker.check(p, Point2(-1, 0), Point2(2, 0), 0.0);
  EXPECT_TRUE(r.valid) << r.problem;
  EXPECT_FALSE(checker.check(p, Point2(-1, 0), Point2(2, 0), 0.01).valid);
}

TEST(PathChecker, ClearanceOfAParallelSegment) {
  PathChecker checker({square(0, 0, 1, 1)});
  Path p;
  p.addSegment(Point2(-1, -0.3), Point2(2, -0.3));
  auto r = checker.check(p, Point2(-1, -0.3), Point2(2, -0.3), 0.2);
  EXPECT_TRUE(r.valid);
  EXPECT_NEAR(r.clearance, 0.3, 1e-12);
  EXPECT_FALSE(checker.check(p, Point2(-1, -0.3), Point2(2, -0.3), 0.4).valid);
}

TEST(PathChecker, SegmentObstacleAndPointObstacle) {
  PathChecker checker({Polygon{0, {Point2(1, -1), Point2(1, 1)}}, Polygon{1, {Point2(5, 0)}}});
  Path through;
  through.addSegment(Point2(0, 0), Point2(2, 0));
  EXPECT_FALSE(checker.check(through, Point2(0, 0), Point2(2, 0), 0.0).valid);
  Path near_point;
  near_point.addSegment(Point2(4, 0.1), Point2(6, 0.1));
  auto r = checker.check(near_point, Point2(4, 0.1), Point2(6, 0.1), 0.05);
  EXPECT_TRUE(r.valid);
  EXPECT_NEAR(r.clearance, 0.1, 1e-12);
}

TEST(PathChecker, InsideABigPolygonFarFromItsEdges) {
  PathChecker checker({square(-10, -10, 10, 10)});
  Path p;
  p.addSegment(Point2(0, 0), Point2(1, 0));
  auto r = checker.check(p, Point2(0, 0), Point2(1, 0), 0.5);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.clearance, 0.0);
}

TEST(PathChecker, ArcAroundACorner) {
  PathChecker checker({square(0, 0, 1, 1)});
  // Around the corner (1,0) at radius 0.2, from below the bottom edge to right of the right edge.
  Path p;
  p.addSegment(Point2(0.5, -0.2), Point2(1, -0.2));
  p.addArc(Arc{Point2(1, 0), 0.2, Point2(1, -0.2), Point2(1.2, 0), true});
  p.addSegment(Point2(1.2, 0), Point2(1.2, 0.5));
  auto r = checker.check(p, Point2(0.5, -0.2), Point2(1.2, 0.5), 0.2);
  EXPECT_TRUE(r.valid) << r.problem;
  EXPECT_NEAR(r.clearance, 0.2, 1e-12);
  // The same arc the long way round (clockwise) runs through the square.
  Path q;
  q.addArc(Arc{Point2(1, 0), 0.2, Point2(1, -0.2), Point2(1.2, 0), false});
  EXPECT_FALSE(checker.check(q, Point2(1, -0.2), Point2(1.2, 0), 0.1).valid);
}

TEST(PathChecker, GapsAndWrongEndsAreReported) {
  PathChecker checker({});
  Path p;
  p.addSegment(Point2(0, 0), Point2(1, 0));
  p.addSegment(Point2(1.1, 0), Point2(2, 0));
  EXPECT_FALSE(checker.check(p, Point2(0, 0), Point2(2, 0), 0.0).valid);
  Path q;
  q.addSegment(Point2(0, 0), Point2(1, 0));
  EXPECT_FALSE(checker.check(q, Point2(0, 0), Point2(2, 0), 0.0).valid);
  EXPECT_TRUE(checker.check(q, Point2(0, 0), Point2(1, 0), 0.0).valid);
  Path bad_arc;
  bad_arc.addArc(Arc{Point2(0, 0), 1.0, Point2(1, 0), Point2(0, 2), true});
  EXPECT_FALSE(checker.check(bad_arc, Point2(1, 0), Point2(0, 2), 0.0).valid);
}

TEST(Path, LengthAndSampling) {
  Path p;
  p.addSegment(Point2(0, 0), Point2(1, 0));
  p.addArc(Arc{Point2(1, 1), 1.0, Point2(1, 0), Point2(2, 1), true});
  EXPECT_NEAR(p.length(), 1.0 + M_PI / 2, 1e-12);
  const auto pts = p.sample(0.1);
  ASSERT_GE(pts.size(), 27u);
  EXPECT_NEAR((pts.back() - Point2(2, 1)).norm(), 0.0, 1e-12);
  for (size_t i = 1; i < pts.size(); ++i) EXPECT_LE((pts[i] - pts[i - 1]).norm(), 0.1 + 1e-12);
  Arc zero{Point2(0, 0), 1.0, Point2(1, 0), Point2(1, 0), true};
  EXPECT_EQ(zero.sweep(), 0.0);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
