// A start inside the planned disc (robot_radius + padding) but outside the robot's own radius backs straight
// out and is planned from there; every path is checked by the independent PathChecker.
#include <gtest/gtest.h>

#include "depth_polygon_nav/planning/path_checker.hpp"
#include "depth_polygon_nav/planning/start_escape.hpp"
#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"

using namespace depth_polygon_nav;

namespace {

Polygon square(double x0, double y0, double x1, double y1) {
  Polygon p;
  p.vertices = {Point2(x0, y0), Point2(x1, y0), Point2(x1, y1), Point2(x0, y1)};
  return p;
}

TEST(StartEscape, OnlyBetweenTheRobotRadiusAndThePlannedOne) {
  const Polygons table = {square(1, -1, 2, 1)};
  EXPECT_FALSE(startEscape(table, Point2(0, 0), 0.28, 0.25));        // 1 m off: nothing to escape
  EXPECT_FALSE(startEscape(table, Point2(0.8, 0), 0.28, 0.25));      // 0.2 m: in collision
  EXPECT_FALSE(startEscape(table, Point2(1.5, 0), 0.28, 0.25));      // inside
  const auto e = startEscape(table, Point2(0.74, 0.3), 0.28, 0.25);  // 0.26 m off its left side
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->to.x(), 1.0 - 0.281, 1e-9);  // straight away from the side, just past the planned radius
  EXPECT_NEAR(e->to.y(), 0.3, 1e-9);
  EXPECT_NEAR(e->clearance, 0.26, 1e-9);
  // A second obstacle 0.3 m behind the robot: no room to back into.
  EXPECT_FALSE(startEscape({table[0], square(0.0, -1, 0.44, 1)}, Point2(0.74, 0.3), 0.28, 0.25));
}

TEST(StartEscape, ARobotThatStoppedCloseToATableIsPlannedAwayFromIt) {
  TangentVisibilityPlanner planner;
  planner.initialize("tangent", NoParameters());
  PlanRequest req;
  req.polygons = {square(1, -1, 2, 1)};
  req.start = Point2(0.74, 0.3);
  req.goal = Point2(3, 0);
  req.radius = 0.28;
  EXPECT_EQ(planner.plan(req).status, PlanStatus::kStartInCollision);
  const PlanResult r = planWithEscape(planner, req, 0.25);
  ASSERT_EQ(r.status, PlanStatus::kOk) << r.message;
  EXPECT_EQ(r.path.start(), req.start);
  EXPECT_NEAR(r.clearance, 0.26, 1e-6);
  EXPECT_NEAR(r.length, r.path.length(), 1e-9);
  // Beyond the way out the path keeps the planned radius, the whole of it the robot's: checked independently.
  const PathChecker checker(req.polygons);
  Path rest;
  rest.pieces.assign(r.path.pieces.begin() + 1, r.path.pieces.end());
  const PathCheckReport after = checker.check(rest, rest.start(), req.goal, 0.28);
  EXPECT_TRUE(after.valid) << after.problem;
  const PathCheckReport whole = checker.check(r.path, req.start, req.goal, 0.25);
  EXPECT_TRUE(whole.valid) << whole.problem;
  EXPECT_NEAR(whole.clearance, 0.26, 1e-6);
}

}  // namespace
