// Path follower and avoidance supervisor (thesis 4.4.5) driving a simulated differential-drive robot.
#include <gtest/gtest.h>

#include <cmath>

#include "depth_polygon_nav/avoidance/avoidance_supervisor.hpp"
#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/avoidance/path_follower.hpp"
#include "depth_polygon_nav/planning/path_checker.hpp"
#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"
#include "unicycle.hpp"

using namespace depth_polygon_nav;

namespace {

constexpr double kDt = 0.05;

// The settings these tests were written for, set here rather than taken from the struct defaults, which
// follow what config/avoidance.yaml ships.
FollowerParams testFollower() {
  FollowerParams f;
  f.max_linear_accel = 0.6;
  return f;
}

SupervisorParams testSupervisor() {
  SupervisorParams p;
  p.follower = testFollower();
  p.margin = 0.0;
  p.check_distance = 1.5;
  p.replan_timeout = 10.0;
  p.wait_time = 0.0;
  return p;
}

Path line(Point2 a, Point2 b) {
  Path p;
  p.addSegment(a, b);
  return p;
}

/// A segment along +x into a quarter turn left (radius 1) and a segment up.
Path lineArcLine() {
  Path p;
  p.addSegment({0, 0}, {2, 0});
  p.addArc(Arc{{2, 1}, 1.0, {2, 0}, {3, 1}, true});
  p.addSegment({3, 1}, {3, 3});
  return p;
}

struct FollowRun {
  PlanarPose pose;
  double max_cross = 0.0;  ///< largest distance from the path after `settle` metres of progress
  double max_v = 0.0, max_w = 0.0, max_dv = 0.0;
  int steps = 0;
};

FollowRun follow(PathFollower& f, PlanarPose pose, double settle, double distance_to(const Point2&),
                 int max_steps = 2000) {
  FollowRun r;
  VelocityCommand prev;
  // Until arrived and stopped.
  for (; r.steps < max_steps && !(f.goalReached() && f.lastCommand().linear == 0.0 && f.lastCommand().angular == 0.0);
       ++r.steps) {
    const VelocityCommand c = f.update(pose, kDt);
    r.max_v = std::max(r.max_v, std::abs(c.linear));
    r.max_w = std::max(r.max_w, std::abs(c.angular));
    r.max_dv = std::max(r.max_dv, std::abs(c.linear - prev.linear) / kDt);
    prev = c;
    drive(pose, c, kDt);
    if (f.progress() > settle) r.max_cross = std::max(r.max_cross, distance_to(pose.position));
  }
  r.pose = pose;
  return r;
}

double toLineArcLine(const Point2& p) {
  const double d1 = (p.x() <= 2) ? std::hypot(std::max(0.0, -p.x()), p.y()) : 1e9;
  const double d2 = (p.x() >= 2 && p.y() <= 1) ? std::abs((p - Point2(2, 1)).norm() - 1.0) : 1e9;
  const double d3 = (p.y() >= 1) ? std::abs(p.x() - 3) : 1e9;
  return std::min({d1, d2, d3});
}

}  // namespace

TEST(PathFollower, ConvergesOntoALineAndStopsAtTheGoal) {
  FollowerParams params = testFollower();
  PathFollower f(params);
  f.setPath(line({0, 0}, {5, 0}));
  // Starts 0.5 m beside the line, heading 30 deg away from it.
  const FollowRun r = follow(f, PlanarPose{{0, 0.5}, 0.5}, 2.5, [](const Point2& p) { return std::abs(p.y()); });
  ASSERT_TRUE(f.goalReached()) << "steps " << r.steps;
  EXPECT_LT(r.max_cross, 0.03);
  EXPECT_LT((r.pose.position - Point2(5, 0)).norm(), params.goal_tolerance + 1e-9);
  EXPECT_LE(r.max_v, params.max_linear + 1e-9);
  EXPECT_LE(r.max_w, params.max_angular + 1e-9);
  EXPECT_LE(r.max_dv, params.max_linear_accel + 1e-6);
  // Arrived means stopped: the robot does not move any more.
  const PlanarPose before = r.pose;
  PlanarPose after = before;
  for (int i = 0; i < 20; ++i) drive(after, f.update(after, kDt), kDt);
  EXPECT_EQ((after.position - before.position).norm(), 0.0);
}

TEST(PathFollower, FollowsAnArcAndTurnsOnTheSpotFirst) {
  FollowerParams params = testFollower();
  PathFollower f(params);
  f.setPath(lineArcLine());
  // Starts on the path facing backwards: it must turn around first, then track segment, arc and segment.
  const FollowRun r = follow(f, PlanarPose{{0, 0}, M_PI}, 0.5, toLineArcLine);
  ASSERT_TRUE(f.goalReached());
  EXPECT_LT(r.max_cross, 0.12);  // pure pursuit cuts the corners by a part of the lookahead
  EXPECT_LT((r.pose.position - Point2(3, 3)).norm(), params.goal_tolerance + 1e-9);
  EXPECT_NEAR(f.progress(), f.track().length(), params.lookahead);
}

TEST(PathFollower, DoesNotCutRoundACornerOnAnArcOfTheRobotRadius) {
  // The path goes round an obstacle's corner at (2, 0.25) on an arc of 0.25 m: pure pursuit with its full
  // 0.4 m lookahead cuts the arc's chord, into the corner's disc; the nearer target of corner_cut does not.
  Path p;
  p.addSegment({0, 0}, {2, 0});
  p.addArc(Arc{{2, 0.25}, 0.25, {2, 0}, {2.25, 0.25}, true});
  p.addSegment({2.25, 0.25}, {2.25, 2});
  const auto intrusion = [](const Point2& q) { return std::max(0.0, 0.25 - (q - Point2(2, 0.25)).norm()); };
  FollowerParams params = testFollower();
  params.lookahead = 0.4;
  params.corner_cut = 1.0;  // the target always lookahead ahead: the old follower
  PathFollower loose(params);
  loose.setPath(p);
  EXPECT_GT(follow(loose, PlanarPose{{0, 0}, 0.0}, 0.0, intrusion).max_cross, 0.05);
  params.corner_cut = 0.02;
  PathFollower tight(params);
  tight.setPath(p);
  const FollowRun r = follow(tight, PlanarPose{{0, 0}, 0.0}, 0.0, intrusion);
  ASSERT_TRUE(tight.goalReached());
  EXPECT_LT(r.max_cross, 0.03);
}

TEST(PathFollower, ArcOnlyPathConvergesFromOutside) {
  PathFollower f(testFollower());
  Path p;
  p.addArc(Arc{{0, 0}, 1.5, {1.5, 0}, {-1.5, 0}, true});  // a half circle ccw
  f.setPath(p);
  const FollowRun r =
      follow(f, PlanarPose{{1.9, 0}, M_PI / 2}, 1.5, [](const Point2& q) { return std::abs(q.norm() - 1.5); });
  ASSERT_TRUE(f.goalReached());
  EXPECT_LT(r.max_cross, 0.06);
}

TEST(PathFollower, NoPathOrBadPoseGivesZero) {
  PathFollower f;
  VelocityCommand c = f.update(PlanarPose{}, kDt);
  EXPECT_EQ(c.linear, 0.0);
  EXPECT_EQ(c.angular, 0.0);
  f.setPath(line({0, 0}, {3, 0}));
  c = f.update(PlanarPose{{std::nan(""), 0}, 0}, kDt);
  EXPECT_EQ(c.linear, 0.0);
  FollowerParams bad;
  bad.lookahead = -1;
  EXPECT_THROW(PathFollower{bad}, ParameterError);
}

// ---------------------------------------------------------------------------------------------------------
namespace {

struct Loop {
  AvoidanceSupervisor sup;
  PlanarPose pose;
  double t = 0.0;
  bool replan_requested = false;
  SupervisorOutput out;

  explicit Loop(const SupervisorParams& p = testSupervisor()) : sup(p) {}
  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      out = sup.update(pose, t);
      replan_requested |= out.request_replan;
      drive(pose, out.command, kDt);
      t += kDt;
    }
  }
  /// Steps until `s` or the step budget is used.
  bool until(AvoidanceState s, int max_steps = 2000) {
    for (int i = 0; i < max_steps; ++i) {
      step();
      if (out.state == s) return true;
    }
    return false;
  }
};

}  // namespace

TEST(AvoidanceSupervisor, BlockageStopsTheRobotAndRequestsAReplan) {
  Loop loop;
  loop.sup.setPath(line({0, 0}, {6, 0}));
  loop.step();
  EXPECT_EQ(loop.out.state, AvoidanceState::kFollowing);
  ASSERT_TRUE(loop.until(AvoidanceState::kFollowing));
  loop.step(60);  // up to speed, past x = 1
  ASSERT_GT(loop.out.command.linear, 0.3);
  const double x_seen = loop.pose.position.x();
  // A person steps onto the path 1.2 m ahead (within check_distance 1.5).
  loop.sup.setObstacles({Point2(x_seen + 1.2, 0.1), Point2(x_seen + 1.25, 0.15)});
  loop.step();
  EXPECT_EQ(loop.out.state, AvoidanceState::kBlocked);
  EXPECT_FALSE(loop.replan_requested);
  ASSERT_TRUE(loop.until(AvoidanceState::kReplanning, 100));
  EXPECT_TRUE(loop.replan_requested);
  EXPECT_EQ(loop.out.command.linear, 0.0);
  // Stopped well before the obstacle (braking within the acceleration limit).
  EXPECT_LT(loop.pose.position.x(), x_seen + 1.2 - 0.25);
  // Waiting: no motion while the blockage stays.
  const Point2 stop = loop.pose.position;
  EXPECT_EQ(loop.out.command.angular, 0.0);
  loop.step(40);
  EXPECT_EQ(loop.out.state, AvoidanceState::kReplanning);
  EXPECT_EQ((loop.pose.position - stop).norm(), 0.0);
}

TEST(AvoidanceSupervisor, ObstacleBesideOrBeyondTheCheckedStretchDoesNotBlock) {
  SupervisorParams params = testSupervisor();
  params.margin = 0.05;
  Loop loop(params);
  loop.sup.setPath(line({0, 0}, {6, 0}));
  loop.sup.setObstacles({Point2(1.0, 0.35), Point2(1.0, -0.32), Point2(4.0, 0.0), Point2(-0.5, 0.0)});
  loop.step(20);
  EXPECT_EQ(loop.out.state, AvoidanceState::kFollowing);
  EXPECT_FALSE(loop.sup.pathBlocked());
  loop.sup.setObstacles({Point2(1.0, 0.29)});  // within robot_radius 0.25 + margin 0.05
  EXPECT_TRUE(loop.sup.pathBlocked());
}

TEST(AvoidanceSupervisor, ResumesTheOldPathWhenTheBlockageGoesAway) {
  SupervisorParams params = testSupervisor();
  params.clear_time = 1.0;
  Loop loop(params);
  loop.sup.setPath(line({0, 0}, {4, 0}));
  loop.step(40);
  loop.sup.setObstacles({Point2(loop.pose.position.x() + 1.0, 0.0)});
  ASSERT_TRUE(loop.until(AvoidanceState::kReplanning, 100));
  const double progress = loop.sup.follower().progress();
  // The person walked past; the planner found no path in the meantime (an empty one does not count).
  loop.sup.setPath(Path{});
  loop.sup.setObstacles({});
  const double cleared = loop.t;
  ASSERT_TRUE(loop.until(AvoidanceState::kFollowing, 100));
  EXPECT_TRUE(loop.out.blocker_gone);  // the Avoidance nodelet takes back what it told the planner
  EXPECT_GE(loop.t - cleared, params.clear_time - 1e-9);
  EXPECT_NEAR(loop.sup.follower().progress(), progress, 0.05);  // the same path, where it was left
  ASSERT_TRUE(loop.until(AvoidanceState::kDone));
  EXPECT_LT((loop.pose.position - Point2(4, 0)).norm(), params.follower.goal_tolerance + 1e-9);
}

TEST(AvoidanceSupervisor, AcceptsANewPathAroundTheObstacle) {
  Loop loop;
  loop.sup.setPath(line({0, 0}, {4, 0}));
  loop.step(30);
  const Point2 person(loop.pose.position.x() + 1.0, 0.0);
  loop.sup.setObstacles({person});
  ASSERT_TRUE(loop.until(AvoidanceState::kReplanning, 100));
  // The planner's new path from the current pose, around the person (0.8 m to the side).
  Path detour;
  const Point2 here = loop.pose.position;
  detour.addSegment(here, {person.x(), 0.8});
  detour.addSegment({person.x(), 0.8}, {4, 0});
  loop.sup.setPath(detour);
  const double arrived = loop.t;
  loop.step();
  EXPECT_EQ(loop.out.state, AvoidanceState::kReplanning);  // clear, but not yet for clear_time
  EXPECT_LT((loop.sup.follower().path().end() - Point2(4, 0)).norm(), 1e-12);
  ASSERT_TRUE(loop.until(AvoidanceState::kFollowing, 100));
  EXPECT_FALSE(loop.out.blocker_gone);  // driving around it: the planner keeps knowing it
  EXPECT_NEAR(loop.t - arrived, SupervisorParams{}.clear_time + kDt, kDt + 1e-9);
  EXPECT_NEAR(loop.sup.follower().path().length(), detour.length(), 1e-12);
  ASSERT_TRUE(loop.until(AvoidanceState::kDone));
  EXPECT_LT((loop.pose.position - Point2(4, 0)).norm(), 0.1 + 1e-9);
}

TEST(AvoidanceSupervisor, ANewPathThroughTheObstacleKeepsTheRobotWaiting) {
  Loop loop;
  loop.sup.setPath(line({0, 0}, {4, 0}));
  loop.sup.setObstacles({Point2(1.0, 0.0)});
  ASSERT_TRUE(loop.until(AvoidanceState::kReplanning, 100));
  for (int i = 0; i < 5; ++i) {
    loop.sup.setPath(line(loop.pose.position, {4, 0.1}));  // the same way again (the model lags behind)
    loop.step(10);
    EXPECT_EQ(loop.out.state, AvoidanceState::kReplanning);
    EXPECT_EQ(loop.out.command.linear, 0.0);
  }
}

TEST(AvoidanceSupervisor, GivesUpAfterTheReplanTimeout) {
  SupervisorParams params = testSupervisor();
  params.replan_timeout = 2.0;
  Loop loop(params);
  loop.sup.setPath(line({0, 0}, {4, 0}));
  loop.sup.setObstacles({Point2(1.0, 0.0)});
  ASSERT_TRUE(loop.until(AvoidanceState::kReplanning, 100));
  const double since = loop.t;
  ASSERT_TRUE(loop.until(AvoidanceState::kFailed, 200));
  EXPECT_NEAR(loop.t - since, params.replan_timeout, 2 * kDt);
  EXPECT_EQ(loop.out.command.linear, 0.0);
  // A new path starts over.
  loop.sup.setObstacles({});
  loop.sup.setPath(line(loop.pose.position, {0, 2}));
  loop.step();
  EXPECT_EQ(loop.out.state, AvoidanceState::kFollowing);
}

TEST(AvoidanceSupervisor, IdleWithoutPath) {
  Loop loop;
  loop.sup.setPath(Path{});
  loop.step(5);
  EXPECT_EQ(loop.out.state, AvoidanceState::kIdle);
  EXPECT_EQ(loop.out.command.linear, 0.0);
  EXPECT_EQ(toString(AvoidanceState::kReplanning), "replanning");
  SupervisorParams bad;
  bad.check_distance = -1.0;
  EXPECT_THROW(AvoidanceSupervisor{bad}, ParameterError);
}

TEST(AvoidanceSupervisor, ParametersByName) {
  MapParameterSource src({{"lookahead", "0.6"}, {"clear_time", "2.5"}, {"robot_radius", "0.3"}});
  const SupervisorParams p = SupervisorParams::from(src);
  EXPECT_EQ(p.follower.lookahead, 0.6);
  EXPECT_EQ(p.clear_time, 2.5);
  EXPECT_EQ(p.robot_radius, 0.3);
  EXPECT_EQ(p.check_distance, SupervisorParams{}.check_distance);
  src.set("max_linear", "0");
  try {
    SupervisorParams::from(src);
    FAIL() << "max_linear = 0 accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("max_linear"), std::string::npos) << e.what();
  }
  src.set("max_linear", "0.4");
  src.set("clear_time", "-1");
  try {
    SupervisorParams::from(src);
    FAIL() << "clear_time = -1 accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("clear_time"), std::string::npos) << e.what();
  }
  const MapParameterSource turn(std::map<std::string, std::string>{{"max_angular", "0.7"}});
  EXPECT_EQ(FollowerParams::from(turn).max_angular, 0.7);
}

TEST(AvoidanceSupervisor, NewLimitsApplyOnTheNextStepAndBadOnesAreRefused) {
  Loop loop;
  loop.sup.setPath(line({0, 0}, {5, 0}));
  loop.step(40);
  EXPECT_NEAR(loop.out.command.linear, SupervisorParams{}.follower.max_linear, 1e-9);
  SupervisorParams slow = testSupervisor();
  slow.follower.max_linear = 0.1;
  loop.sup.setParams(slow);
  loop.step(40);
  EXPECT_EQ(loop.out.state, AvoidanceState::kFollowing);
  EXPECT_NEAR(loop.out.command.linear, 0.1, 1e-9);
  SupervisorParams bad = slow;
  bad.follower.max_linear_accel = 0.0;
  EXPECT_THROW(loop.sup.setParams(bad), ParameterError);
  EXPECT_EQ(loop.sup.params().follower.max_linear_accel, slow.follower.max_linear_accel);
  EXPECT_EQ(loop.sup.follower().params().max_linear_accel, slow.follower.max_linear_accel);
}

namespace {
/// A loop whose robot drives (0,0) -> (2,0) with +y as the goal's yaw (tolerance 0.05 rad).
Loop toTurnAtTheEnd() {
  SupervisorParams params = testSupervisor();
  params.yaw_goal_tolerance = 0.05;
  Loop loop(params);
  loop.sup.setPath(line({0, 0}, {2, 0}));
  loop.sup.setGoalYaw(M_PI / 2);
  return loop;
}
}  // namespace

TEST(AvoidanceSupervisor, TurnsToTheGoalYawAfterArriving) {
  Loop loop = toTurnAtTheEnd();
  const SupervisorParams& params = loop.sup.params();
  ASSERT_TRUE(loop.until(AvoidanceState::kTurning));
  EXPECT_LT((loop.pose.position - Point2(2, 0)).norm(), params.follower.goal_tolerance + 1e-9);
  ASSERT_TRUE(loop.until(AvoidanceState::kDone, 400));
  EXPECT_LT(std::abs(std::remainder(loop.pose.yaw - M_PI / 2, 2 * M_PI)), params.yaw_goal_tolerance + 0.02);
  EXPECT_LT((loop.pose.position - Point2(2, 0)).norm(), params.follower.goal_tolerance + 0.02);  // on the spot
  loop.step(20);  // braked to a standstill at the heading
  EXPECT_EQ(loop.out.state, AvoidanceState::kDone);
  EXPECT_EQ(loop.out.command.angular, 0.0);
  EXPECT_EQ(loop.out.command.linear, 0.0);
}

TEST(AvoidanceSupervisor, DoneOnlyAtRestOnTheHeadingEvenWhenTheRobotLagsACommand) {
  // A real base (and the simulator) acts on a command one control step after it is sent: a turn braked on
  // entering the tolerance carries on past it. Done must mean standing still on the heading.
  Loop loop = toTurnAtTheEnd();
  const SupervisorParams& params = loop.sup.params();
  VelocityCommand applied;
  const auto lagged_step = [&] {
    loop.out = loop.sup.update(loop.pose, loop.t);
    drive(loop.pose, applied, kDt);
    applied = loop.out.command;
    loop.t += kDt;
  };
  bool done = false;
  for (int i = 0; i < 800 && !done; ++i) {
    lagged_step();
    done = loop.out.state == AvoidanceState::kDone;
  }
  ASSERT_TRUE(done) << "stuck at yaw " << loop.pose.yaw;
  EXPECT_LE(std::abs(loop.out.command.angular), params.stopped_speed);
  EXPECT_LE(std::abs(loop.out.command.linear), params.stopped_speed);
  for (int i = 0; i < 20; ++i) lagged_step();
  EXPECT_EQ(loop.out.state, AvoidanceState::kDone);
  EXPECT_LE(std::abs(std::remainder(loop.pose.yaw - M_PI / 2, 2 * M_PI)), params.yaw_goal_tolerance);
}

TEST(AvoidanceSupervisor, ReplansOfTheReachedGoalDoNotInterruptTheTurn) {
  // The planner replans on every frame, from wherever the robot stands, to the same goal.
  Loop loop = toTurnAtTheEnd();
  ASSERT_TRUE(loop.until(AvoidanceState::kTurning));
  bool done = false;
  for (int i = 0; i < 400 && !done; ++i) {
    if ((loop.pose.position - Point2(2, 0)).norm() > 1e-6) loop.sup.setPath(line(loop.pose.position, {2, 0}));
    loop.step();
    done = loop.out.state == AvoidanceState::kDone;
  }
  ASSERT_TRUE(done) << "stuck at yaw " << loop.pose.yaw;
  EXPECT_LT(std::abs(std::remainder(loop.pose.yaw - M_PI / 2, 2 * M_PI)), loop.sup.params().yaw_goal_tolerance + 0.02);
}

TEST(AvoidanceSupervisor, WithoutAGoalYawArrivalIsDone) {
  Loop loop;
  loop.sup.setPath(line({0, 0}, {2, 0}));
  ASSERT_TRUE(loop.until(AvoidanceState::kDone));
}

TEST(AvoidanceSupervisor, CancelBrakesWithinTheDecelerationLimit) {
  Loop loop;
  loop.sup.setPath(line({0, 0}, {6, 0}));
  loop.step(60);
  const double v = loop.out.command.linear;
  ASSERT_GT(v, 0.3);
  loop.sup.cancel();
  loop.step();
  EXPECT_EQ(loop.out.state, AvoidanceState::kIdle);
  EXPECT_NEAR(loop.out.command.linear, v - testSupervisor().follower.max_linear_accel * kDt, 1e-9);
  const double brake_time = v / testSupervisor().follower.max_linear_accel;
  loop.step(static_cast<int>(std::ceil(brake_time / kDt)));
  EXPECT_EQ(loop.out.command.linear, 0.0);
}

TEST(AvoidanceSupervisor, HoldsAPathAroundTheBlockerBackForWaitTime) {
  SupervisorParams params = testSupervisor();
  params.wait_time = 2.0;
  params.clear_time = 0.5;
  Loop loop(params);
  loop.sup.setPath(line({0, 0}, {4, 0}));
  loop.step(30);
  const Point2 person(loop.pose.position.x() + 1.0, 0.0);
  loop.sup.setObstacles({person});
  ASSERT_TRUE(loop.until(AvoidanceState::kReplanning, 100));
  Path detour;
  detour.addSegment(loop.pose.position, {person.x(), 0.8});
  detour.addSegment({person.x(), 0.8}, {4, 0});

  // The person walks on before wait_time: the old path is resumed, the detour forgotten.
  Loop walker = loop;
  walker.sup.setPath(detour);
  walker.step(5);
  EXPECT_EQ(walker.out.state, AvoidanceState::kReplanning);
  walker.sup.setObstacles({});
  ASSERT_TRUE(walker.until(AvoidanceState::kFollowing, 100));
  EXPECT_NEAR(walker.sup.follower().path().length(), 4.0, 1e-9);
  ASSERT_TRUE(walker.until(AvoidanceState::kDone));

  // The person stays: the detour is driven once wait_time has passed since the stop.
  const double stopped = loop.t;
  loop.sup.setPath(detour);
  ASSERT_TRUE(loop.until(AvoidanceState::kFollowing, 200));
  EXPECT_GE(loop.t - stopped, params.wait_time);
  EXPECT_NEAR(loop.sup.follower().path().length(), detour.length(), 1e-9);
  ASSERT_TRUE(loop.until(AvoidanceState::kDone));
}

namespace {

/// The points a depth frame gives of an axis-aligned box: its outline every 2 cm.
Points2 outlinePoints(const Point2& lo, const Point2& hi) {
  Points2 out;
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += 0.02) {
    out.emplace_back(x, lo.y());
    out.emplace_back(x, hi.y());
  }
  for (double y = lo.y(); y <= hi.y() + 1e-9; y += 0.02) {
    out.emplace_back(lo.x(), y);
    out.emplace_back(hi.x(), y);
  }
  return out;
}

Polygon box(int id, const Point2& lo, const Point2& hi) {
  return Polygon{id, {lo, Point2(hi.x(), lo.y()), hi, Point2(lo.x(), hi.y())}};
}

}  // namespace

TEST(AvoidanceSupervisor, APathThroughANarrowDoorIsNotBlockedByItsFrame) {
  // A door 0.56 m wide: the planner (robot_radius 0.25) passes 0.28 m from either frame, inside the check's
  // 0.25 + 0.05. The frame it planned through must not block the path, or every replan gives it again.
  SupervisorParams params = testSupervisor();
  params.margin = 0.05;
  PlanRequest req;
  req.polygons = {box(0, {1.9, 0.28}, {2.1, 3.0}), box(1, {1.9, -3.0}, {2.1, -0.28})};
  req.start = {1.0, 0.0};  // the door within check_distance
  req.goal = {4.0, 0.0};
  req.radius = params.robot_radius;
  req.safety_radius = 0.5;
  TangentVisibilityPlanner planner;
  planner.initialize("planner", MapParameterSource(std::map<std::string, std::string>{}));
  const PlanResult plan = planner.plan(req);
  ASSERT_EQ(plan.status, PlanStatus::kOk) << plan.message;
  ASSERT_NEAR(plan.clearance, 0.28, 1e-6);
  ASSERT_TRUE(PathChecker(req.polygons).check(plan.path, req.start, req.goal, req.radius).valid);
  Points2 frame = outlinePoints({1.9, 0.28}, {2.1, 3.0});
  for (const Point2& p : outlinePoints({1.9, -3.0}, {2.1, -0.28})) frame.push_back(p);

  // Without the planner's clearance the full radius is checked and the door frame blocks.
  Loop unaware(params);
  unaware.pose.position = req.start;
  unaware.sup.setPath(plan.path);
  unaware.sup.setObstacles(frame);
  EXPECT_NEAR(unaware.sup.checkRadius(), 0.30, 1e-12);
  EXPECT_TRUE(unaware.sup.pathBlockedBy(frame));

  Loop loop(params);
  loop.pose.position = req.start;
  loop.sup.setPath(plan.path, plan.clearance);
  EXPECT_NEAR(loop.sup.checkRadius(), 0.26, 1e-12);
  loop.sup.setObstacles(frame);
  for (int i = 0; i < 400 && loop.out.state != AvoidanceState::kDone; ++i) {
    loop.step();
    ASSERT_NE(loop.out.state, AvoidanceState::kBlocked) << "at x = " << loop.pose.position.x();
  }
  EXPECT_EQ(loop.out.state, AvoidanceState::kDone);
  EXPECT_GT(loop.pose.position.x(), 3.8);

  // Something new in the door, closer than the planned clearance, still blocks.
  Loop person(params);
  person.pose.position = req.start;
  person.sup.setPath(plan.path, plan.clearance);
  Points2 with_person = frame;
  with_person.emplace_back(2.0, 0.2);
  EXPECT_TRUE(person.sup.pathBlockedBy(with_person));
  // Where there is room, the margin is kept: a wide-open path is checked at robot_radius + margin.
  Loop open(params);
  open.sup.setPath(line({0, 0}, {4, 0}), 2.0);
  EXPECT_NEAR(open.sup.checkRadius(), 0.30, 1e-12);
  // A path closer than robot_radius (the planner's radius is smaller) is still checked at robot_radius.
  open.sup.setPath(line({0, 0}, {4, 0}), 0.1);
  EXPECT_NEAR(open.sup.checkRadius(), params.robot_radius, 1e-12);
}

TEST(AvoidanceSupervisor, AStopWhileSpeedingUpBrakesAtOnce) {
  // The step that finds the way blocked brakes from the speed the robot drives at: not from the speed that step
  // would have raised it to, which would keep it at its speed for one more control period.
  Loop loop;
  loop.sup.setPath(line({0, 0}, {6, 0}));
  loop.step(4);  // speeding up
  const double v = loop.out.command.linear;
  const double a = testSupervisor().follower.max_linear_accel;
  ASSERT_GT(v, 0.0);
  ASSERT_LT(v, testSupervisor().follower.max_linear);
  loop.sup.setObstacles({Point2(loop.pose.position.x() + 0.8, 0.0)});
  loop.step();
  EXPECT_EQ(loop.out.state, AvoidanceState::kBlocked);
  EXPECT_NEAR(loop.out.command.linear, std::max(0.0, v - a * kDt), 1e-12);
}
