// ObstacleSources without ROS: each sensor's points count for its own timeout, frames out of
// order are refused, each source tracks its own walkers, and a time jump starts afresh.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "depth_polygon_nav/avoidance/obstacle_sources.hpp"

using namespace depth_polygon_nav;

namespace {

using Values = std::map<std::string, std::string>;

ObstacleSources threeSources() { return ObstacleSources({"obstacle_points", "scan", "virtual_scan"}); }

TEST(ObstacleSources, EachSourceCountsForItsOwnTimeout) {
  ObstacleSources sources = threeSources();
  sources.setTimeouts({0.5, 2.0, 1.0});
  EXPECT_TRUE(sources.store(0, {Point2(1, 0)}, 10.0, 10.0));
  EXPECT_TRUE(sources.store(1, {Point2(2, 0), Point2(2, 1)}, 10.0, 10.0));
  EXPECT_EQ(sources.merge(10.4).points.size(), 3u);
  const ObstacleSources::Merged later = sources.merge(10.6);  // the depth frame is too old, the scan is not
  ASSERT_EQ(later.points.size(), 2u);
  EXPECT_EQ(later.points[0], Point2(2, 0));
  ASSERT_EQ(later.velocities.size(), 2u);
  EXPECT_EQ(later.velocities[0], Point2::Zero());
  EXPECT_TRUE(sources.merge(12.1).points.empty());
}

TEST(ObstacleSources, AFrameOutOfOrderIsRefused) {
  ObstacleSources sources = threeSources();
  ASSERT_TRUE(sources.store(0, {Point2(1, 0)}, 10.0, 10.0));
  EXPECT_FALSE(sources.inOrder(0, 9.9));
  EXPECT_FALSE(sources.store(0, {Point2(5, 5)}, 9.9, 9.9));
  ASSERT_EQ(sources.points(0).size(), 1u);
  EXPECT_EQ(sources.points(0)[0], Point2(1, 0));
  EXPECT_TRUE(sources.inOrder(1, 9.9));                       // another source keeps its own order
  EXPECT_TRUE(sources.store(0, {Point2(2, 0)}, 10.0, 10.0));  // the same stamp again is in order
}

TEST(ObstacleSources, TimeoutsFromParametersDefaultToObstacleTimeout) {
  ObstacleSources sources = threeSources();
  const auto defaults = sources.timeoutsFrom(NoParameters());
  EXPECT_EQ(defaults, std::vector<double>({1.0, 1.0, 1.0}));
  const auto set =
      sources.timeoutsFrom(MapParameterSource(Values{{"obstacle_timeout", "0.7"}, {"virtual_scan_timeout", "0.2"}}));
  EXPECT_EQ(set, std::vector<double>({0.7, 0.7, 0.2}));
  try {
    sources.timeoutsFrom(MapParameterSource(Values{{"scan_timeout", "0"}}));
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("scan_timeout"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sources.timeoutsFrom(MapParameterSource(Values{{"obstacle_timeout", "nan"}})), ParameterError);
  EXPECT_THROW(sources.setTimeouts({1.0}), std::invalid_argument);
  EXPECT_EQ(sources.timeout(2), 1.0);
}

/// A person-sized blob at x = 2 + speed * t, seen at t.
Points2 walker(double t, double speed) {
  Points2 out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out.emplace_back(2.0 + speed * t + 0.05 * i, 0.05 * j);
  return out;
}

TEST(ObstacleSources, EachSourceTracksItsWalkersAndCoastsThemWhenLost) {
  ObstacleSources sources = threeSources();
  sources.setTimeouts({10.0, 10.0, 10.0});
  for (int k = 0; k <= 10; ++k) sources.store(1, walker(0.1 * k, 1.0), 0.1 * k, 0.1 * k);
  ObstacleSources::Merged m = sources.merge(1.0);
  ASSERT_FALSE(m.velocities.empty());
  EXPECT_NEAR(m.velocities[0].x(), 1.0, 0.2);
  // The depth source saw none of it: its own tracker has no walker.
  sources.store(0, walker(1.0, 0.0), 1.0, 1.0);
  EXPECT_EQ(sources.points(0).size(), walker(1.0, 0.0).size());
  // The laser loses sight of them: they are carried on, moving.
  sources.store(1, {}, 1.1, 1.1);
  ASSERT_FALSE(sources.points(1).empty());
  m = sources.merge(1.1);
  bool moving = false;
  for (const Point2& v : m.velocities) moving |= v.norm() > 0.5;
  EXPECT_TRUE(moving);
}

TEST(ObstacleSources, ATimeJumpBackKeepsThePointsAndStartsTheOrderAfresh) {
  ObstacleSources sources = threeSources();
  ASSERT_TRUE(sources.store(0, {Point2(1, 0)}, 100.0, 100.0));
  sources.resetTime(3.0);                           // a looped bag
  EXPECT_EQ(sources.merge(3.5).points.size(), 1u);  // counted from the new time
  EXPECT_TRUE(sources.merge(4.5).points.empty());
  EXPECT_TRUE(sources.store(0, {Point2(2, 0)}, 3.1, 3.1));  // no longer older than the frame before the jump
  EXPECT_TRUE(sources.merge(3.0).points.size() == 1u);
  EXPECT_TRUE(sources.merge(0.0).points.size() == 1u);
  EXPECT_EQ(sources.name(2), "virtual_scan");
}

}  // namespace

TEST(ObstacleSources, AMemorySourceIsStaticUntrackedAndDoesNotTimeOut) {
  ObstacleSources sources({"obstacle_points", "world_points"});
  sources.setMemory(1);
  EXPECT_TRUE(sources.memory(1));
  EXPECT_FALSE(sources.memory(0));
  const auto timeouts = sources.timeoutsFrom(MapParameterSource(Values{{"world_points_timeout", "0"}}));
  EXPECT_EQ(timeouts[0], 1.0);
  EXPECT_TRUE(std::isinf(timeouts[1]));  // no key read: a bad one is no error
  sources.setTimeouts(timeouts);
  // A table top seen moving into the map (frame after frame shifted): still static, no tracker runs on it.
  for (int k = 0; k <= 10; ++k) sources.store(1, walker(0.1 * k, 1.0), 0.1 * k, 0.1 * k);
  const ObstacleSources::Merged m = sources.merge(100.0);  // long after its last update
  ASSERT_EQ(m.points.size(), walker(1.0, 1.0).size());
  for (const Point2& v : m.velocities) EXPECT_EQ(v, Point2::Zero());
}

TEST(ObstacleSources, StoredPointsNearSomeoneWalkingAreTheirsNotObstacles) {
  ObstacleSources sources({"scan", "world_points"});
  sources.setMemory(1);
  for (int k = 0; k <= 10; ++k) sources.store(0, walker(0.1 * k, 1.0), 0.1 * k, 0.1 * k);
  const Points2 seen = sources.merge(1.0).points;
  ASSERT_FALSE(seen.empty());
  // The map holds a moment of the walker (0.2 m behind them) and a wall 3 m away.
  sources.store(1, {seen.front() - Point2(0.2, 0.0), seen.front() + Point2(0.0, 3.0)}, 1.0, 1.0);
  const ObstacleSources::Merged m = sources.merge(1.0);
  size_t stored = 0;
  for (size_t i = 0; i < m.points.size(); ++i)
    if (m.velocities[i].isZero()) {
      ++stored;
      EXPECT_NEAR(m.points[i].y(), seen.front().y() + 3.0, 1e-12);
    }
  EXPECT_EQ(stored, 1u);
  // Once nobody walks there, the stored point counts again.
  ObstacleSources quiet({"scan", "world_points"});
  quiet.setMemory(1);
  quiet.store(1, {seen.front() - Point2(0.2, 0.0)}, 1.0, 1.0);
  EXPECT_EQ(quiet.merge(1.0).points.size(), 1u);
}
