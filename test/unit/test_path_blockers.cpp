// pathBlockers: what the Avoidance sends the Planner after a stop.
#include <gtest/gtest.h>

#include "depth_polygon_nav/avoidance/path_blockers.hpp"

using namespace depth_polygon_nav;

namespace {

TEST(PathBlockers, TheNearestOutsideTheRobotWithinReachOnePerCell) {
  PointThinning thinning(0.1);
  const Point2 robot(1, 1);
  const Points2 obstacles = {Point2(1.1, 1.0),    // inside the robot's disc: cannot be planned around
                             Point2(2.5, 1.0),    // 1.5 m
                             Point2(1.04, 1.64),  // 0.64 m
                             Point2(1.05, 1.66),  // the same 0.1 m cell as the one before, farther
                             Point2(4.0, 1.0)};   // beyond reach
  const Points2 b = pathBlockers(obstacles, robot, 0.3, 2.0, thinning, 10);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0], Point2(1.04, 1.64));
  EXPECT_EQ(b[1], Point2(2.5, 1.0));
  const Points2 one = pathBlockers(obstacles, robot, 0.3, 2.0, thinning, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0], Point2(1.04, 1.64));
  EXPECT_TRUE(pathBlockers({}, robot, 0.3, 2.0, thinning, 10).empty());
}

}  // namespace
