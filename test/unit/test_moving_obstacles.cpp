// People who walk: the obstacle tracker's velocities, the predicted conflicts, and the supervisor driving across
// a person's way in every phase of their walk without being walked into.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "depth_polygon_nav/avoidance/avoidance_supervisor.hpp"
#include "depth_polygon_nav/avoidance/motion_prediction.hpp"
#include "depth_polygon_nav/tracking/obstacle_tracker.hpp"
#include "unicycle.hpp"

using namespace depth_polygon_nav;

namespace {

constexpr double kPersonRadius = 0.22;

/// The half of a person's outline that faces `viewer`, as a laser sees it (2 cm noise).
Points2 personPoints(const Point2& center, const Point2& viewer, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  const Point2 toward = (viewer - center).normalized();
  const double a0 = std::atan2(toward.y(), toward.x());
  Points2 out;
  for (int i = -10; i <= 10; ++i) {
    const double a = a0 + i * (M_PI / 2) / 10;
    out.push_back(center + (kPersonRadius + noise(rng)) * Point2(std::cos(a), std::sin(a)));
  }
  return out;
}

Points2 wallPoints(const Point2& a, const Point2& b, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  Points2 out;
  const int n = static_cast<int>((b - a).norm() / 0.03);
  for (int i = 0; i <= n; ++i) out.push_back(a + (b - a) * i / n + Point2(noise(rng), noise(rng)));
  return out;
}

/// Back and forth between y = -2 and y = 2 at x = 2.5, 0.9 m/s; `phase` s into the walk.
Point2 walker(double t, double phase) {
  const double period = 8.0 / 0.9;
  const double u = std::fmod(t + phase, period) * 0.9;  // m walked in this period
  return {2.5, u < 4.0 ? 2.0 - u : -2.0 + (u - 4.0)};
}

}  // namespace

TEST(ObstacleTracker, AWalkingPersonGetsItsVelocityAndWallsAndBoxesStayStatic) {
  std::mt19937 rng(1);
  ObstacleTracker tracker;
  const Point2 viewer(0, 0);
  Points2 velocity;
  size_t person_points = 0;
  for (int k = 0; k <= 30; ++k) {  // one second at 30 Hz
    const double t = k / 30.0;
    Points2 pts = personPoints({2.5, 2.0 - 0.9 * t}, viewer, rng);
    person_points = pts.size();
    for (const auto& p : wallPoints({4, -3}, {4, 3}, rng)) pts.push_back(p);
    for (const auto& p : personPoints({1.5, -1.0}, viewer, rng)) pts.push_back(p);  // someone standing
    velocity = tracker.update(pts, 100.0 + t);
  }
  for (size_t i = 0; i < person_points; ++i) {
    EXPECT_NEAR(velocity[i].x(), 0.0, 0.1);
    EXPECT_NEAR(velocity[i].y(), -0.9, 0.1);
  }
  for (size_t i = person_points; i < velocity.size(); ++i) EXPECT_TRUE(velocity[i].isZero()) << i;
  // Only the wall and the one standing (tracked for a second) are known to stand still.
  for (size_t i = 0; i < velocity.size(); ++i) EXPECT_EQ(tracker.settled()[i], i >= person_points) << i;
  // Someone just appeared: not yet settled, though not yet seen moving either; the wall is settled at once.
  ObstacleTracker fresh;
  Points2 pts = personPoints({1.0, 1.0}, viewer, rng);
  const size_t n = pts.size();
  for (const auto& p : wallPoints({4, -3}, {4, 3}, rng)) pts.push_back(p);
  fresh.update(pts, 0.0);
  for (size_t i = 0; i < pts.size(); ++i) EXPECT_EQ(fresh.settled()[i], i >= n) << i;
}

TEST(ObstacleTracker, SomeoneWhoStopsWalkingKeepsTheirVelocityForAMomentAndIsSettledAfterStandingStill) {
  std::mt19937 rng(3);
  ObstacleTracker tracker;
  const Point2 viewer(0, 0);
  for (int k = 0; k <= 30; ++k) tracker.update(personPoints({2.5, 2.0 - 0.9 * k / 30.0}, viewer, rng), k / 30.0);
  // Stopped at (2.5, 1.1), as when turning around or walking out of view: slow at once, still predicted on for a
  // moment and not to be stored for 1.5 s.
  std::vector<bool> settled_while_stopping;
  Points2 v;
  for (int k = 31; k <= 120; ++k) {
    v = tracker.update(personPoints({2.5, 1.1}, viewer, rng), k / 30.0);
    if (k <= 75) settled_while_stopping.push_back(tracker.settled().front());
    if (k == 40) {
      EXPECT_LT(v.front().y(), -0.3);
    }
  }
  for (size_t i = 0; i < settled_while_stopping.size(); ++i) EXPECT_FALSE(settled_while_stopping[i]) << i;
  EXPECT_TRUE(v.front().isZero());  // 3 s standing
  EXPECT_TRUE(tracker.settled().front());
}

TEST(ObstacleTracker, APieceThatSplitsOffSomeoneWalkingIsNotSettledLikeSomethingNew) {
  // A sliver of the walker stays behind where they were (at the edge of the sensor's view) while they walk on:
  // it stands still, but it is not stored for four histories, like the walker who stops. A box that appears
  // far from anyone walking is settled after one history, as before.
  std::mt19937 rng(5);
  ObstacleTracker tracker;
  const Point2 viewer(0, 0), sliver(2.5, 1.3), box(1.0, -1.5);
  for (int k = 0; k <= 30; ++k) tracker.update(personPoints({2.5, 2.0 - 0.9 * k / 30.0}, viewer, rng), k / 30.0);
  std::vector<int> sliver_settled, box_settled;  // frames settled, per frame from the split on
  for (int k = 31; k <= 120; ++k) {
    const double t = k / 30.0;
    Points2 points = personPoints({2.5, 2.0 - 0.9 * t}, viewer, rng);
    const size_t walker = points.size();
    for (int i = 0; i < 3; ++i) points.push_back(sliver + Point2(0.0, 0.03 * i));
    const size_t pieces = points.size();
    for (int i = 0; i < 3; ++i) points.push_back(box + Point2(0.03 * i, 0.0));
    tracker.update(points, t);
    sliver_settled.push_back(tracker.settled()[walker]);
    box_settled.push_back(tracker.settled()[pieces]);
  }
  const auto first = [](const std::vector<int>& v) {
    return static_cast<int>(std::find(v.begin(), v.end(), 1) - v.begin());
  };
  // 30 frames a second: the box after ~0.5 s, the sliver only after 2 s still.
  EXPECT_LE(first(box_settled), 17);
  EXPECT_GE(first(sliver_settled), 59);
  EXPECT_LT(first(sliver_settled), 90);  // but it is settled once it has stood still long enough
}

TEST(ObstacleTracker, ABigObjectIsStaticEvenWhenItMovesAndTimeGoingBackStartsAfresh) {
  std::mt19937 rng(2);
  ObstacleTracker tracker;
  Points2 v;
  for (int k = 0; k <= 30; ++k) v = tracker.update(wallPoints({3, -1 + 0.03 * k}, {3, 1 + 0.03 * k}, rng), k / 30.0);
  for (const auto& p : v) EXPECT_TRUE(p.isZero());

  for (int k = 0; k <= 30; ++k) v = tracker.update(personPoints({2, 0.03 * k}, {0, 0}, rng), 10 + k / 30.0);
  ASSERT_GT(v.front().norm(), 0.5);
  v = tracker.update(personPoints({2, 0.9}, {0, 0}, rng), 5.0);  // a replayed bag
  EXPECT_TRUE(v.front().isZero());
  EXPECT_EQ(tracker.tracks(), 1u);
  EXPECT_THROW(ObstacleTracker(TrackerParams{0.1, 1.0, 2.5, 0.3, 0.0}), ParameterError);
  // Points that cannot be placed are static, and nothing is grouped from them.
  v = tracker.update({Point2(std::nan(""), 0), Point2(1e300, 0)}, 6.0);
  EXPECT_TRUE(v[0].isZero() && v[1].isZero());
}

TEST(MotionPrediction, ConflictsOnlyWhereTheRobotAndTheWalkerMeet) {
  Path path;
  path.addSegment({0, 0}, {5, 0});
  const SampledPath track(path, 0.02);
  FollowerParams limits;
  limits.max_linear = 0.4;
  limits.max_linear_accel = 1.0;
  // Someone 1.5 m to the side of x = 1.2, walking at the path at 0.9 m/s: there in 1.67 s, when the robot
  // driving on at 0.4 m/s is there too.
  const MovingPoints coming{{Point2(1.2, 1.5), Point2(0, -0.9)}};
  const double drive_on = predictPlan(track, 0.5, 0.4, 3.0, limits, coming, 0.3, 3.0).conflict;
  EXPECT_GT(drive_on, 1.0);
  EXPECT_LT(drive_on, 1.8);
  // Braking now, the robot stands 0.58 m short of their line: they pass in front.
  const PlanOutcome brake = predictPlan(track, 0.5, 0.4, 0.0, limits, coming, 0.3, 3.0);
  EXPECT_TRUE(brake.clear());
  EXPECT_GT(brake.slack, 0.0);
  // Walking away: no conflict whatever the robot does.
  const MovingPoints going{{Point2(1.2, 0.5), Point2(0, 0.9)}};
  EXPECT_TRUE(predictPlan(track, 0.5, 0.4, 3.0, limits, going, 0.3, 3.0).clear());
  // Someone 5 m off arrives after the standing robot's 3 s, not after 6.
  const MovingPoints far{{Point2(0.6, 5.0), Point2(0, -0.9)}};
  EXPECT_TRUE(predictPlan(track, 0.5, 0.4, 0.0, limits, far, 0.3, 3.0).clear());
  EXPECT_FALSE(predictPlan(track, 0.5, 0.4, 0.0, limits, far, 0.3, 6.0).clear());
  // Standing in their way: a conflict at once (the robot stands in their line), and they would walk right
  // through the robot.
  const MovingPoints at_robot{{Point2(0.5, 1.5), Point2(0, -0.9)}};
  const PlanOutcome stand = predictPlan(track, 0.5, 0.0, 0.0, limits, at_robot, 0.3, 3.0);
  EXPECT_EQ(stand.conflict, 0.0);
  EXPECT_LT(stand.slack, -0.3);
  // Someone coming head-on along the path: standing in their line is a conflict at once. Standing 2 m to the
  // side of where someone crossing walked lately is fine, 0.2 m from it is not.
  const MovingPoints head_on{{Point2(2.0, 0.0), Point2(-0.9, 0)}};
  EXPECT_NEAR(predictPlan(track, 0.5, 0.0, 0.0, limits, head_on, 0.3, 3.0).conflict, 0.0, 1e-9);
  EXPECT_TRUE(predictPlan(track, 0.5, 0.0, 0.0, limits, {}, 0.3, 3.0, {Point2(0.5, 2.0)}).clear());
  EXPECT_FALSE(predictPlan(track, 0.5, 0.0, 0.0, limits, {}, 0.3, 3.0, {Point2(0.5, 0.2)}).clear());
  // Driving on out of their way comes less close, though it does not get clear.
  const PlanOutcome out = predictPlan(track, 0.5, 0.0, 3.0, limits, at_robot, 0.3, 3.0);
  EXPECT_GT(out.slack, stand.slack + 0.2);
  // A plan that crosses their line in time but ends standing in it is met when they come back (turning at a
  // wall 1 m beyond the path).
  MovingPoints back{{Point2(1.2, -0.3), Point2(0, -0.9)}};
  back[0].turn_after = turnDistance(back[0].position, back[0].velocity, {Point2(1.2, -2.0)}, 10.0);
  EXPECT_FALSE(predictPlan(track, 1.0, 0.4, 0.2, limits, back, 0.3, 3.0).clear());
  EXPECT_TRUE(predictPlan(track, 1.0, 0.4, 0.2, limits, back, 0.3, 0.5).clear());
  EXPECT_TRUE(predictPlan(track, 0.5, 0.4, 3.0, limits, {}, 0.3, 3.0).clear());
}

namespace {

struct Crossing {
  bool reached = false;
  double closest = 1e9;  ///< m between the robot's and the walker's centres
  double time = 0.0;     ///< s to the goal
};

/// The robot (radius 0.25) drives (0,0) -> (5,0) through a hall 5 m wide while the walker crosses; the laser's
/// points go through the tracker into the supervisor, as in the Avoidance nodelet. The robot starts standing at
/// (start_x, 0); with `stopped_for` > 0 something stands on the path 0.8 m ahead of it for that long.
Crossing cross(double phase, double prediction_time, double start_x = 0.0, double stopped_for = 0.0) {
  std::mt19937 rng(static_cast<unsigned>(phase * 100));
  SupervisorParams params;
  params.follower.max_linear = 0.4;
  params.follower.max_linear_accel = 1.0;
  params.margin = 0.05;
  params.check_distance = 1.2;
  params.clear_time = 1.0;
  params.replan_timeout = 10.0;
  params.wait_time = 0.0;
  params.prediction_time = prediction_time;
  AvoidanceSupervisor sup(params);
  ObstacleTracker tracker;
  Path path;
  path.addSegment({start_x, 0}, {5, 0});
  sup.setPath(path);
  PlanarPose pose;
  pose.position.x() = start_x;
  Crossing c;
  const double dt = 0.1;  // control at 10 Hz, the laser at 10 Hz
  for (double t = 0; t < 60.0; t += dt) {
    const Point2 person = walker(t, phase);
    c.closest = std::min(c.closest, (person - pose.position).norm());
    Points2 around = personPoints(person, pose.position, rng);
    for (const double y : {-2.5, 2.5})  // the hall's side walls, where the walker turns
      for (const auto& p : wallPoints({pose.position.x() - 1.0, y}, {pose.position.x() + 3.0, y}, rng))
        around.push_back(p);
    Points2 seen;  // the laser looks ahead, 90 degrees to either side
    for (const auto& p : around) {
      const Point2 d = p - pose.position;
      if (d.x() * std::cos(pose.yaw) + d.y() * std::sin(pose.yaw) >= 0.0) seen.push_back(p);
    }
    if (t < stopped_for) seen.emplace_back(start_x + 0.8, 0.0);
    Points2 vel = tracker.update(seen, t);
    for (const MovingPoint& m : tracker.coasting()) {
      seen.push_back(m.position);
      vel.push_back(m.velocity);
    }
    sup.setObstacles(seen, vel);
    const SupervisorOutput out = sup.update(pose, t);
    if (out.state == AvoidanceState::kDone) {
      c.reached = true;
      c.time = t;
      break;
    }
    drive(pose, out.command, dt);
  }
  return c;
}

}  // namespace

TEST(AvoidanceSupervisor, CrossesAWalkersWayInEveryPhaseWithoutBeingWalkedInto) {
  const double contact = 0.25 + kPersonRadius;
  int touched_without_prediction = 0;
  for (int k = 0; k < 16; ++k) {
    const double phase = k * (8.0 / 0.9) / 16;
    const Crossing c = cross(phase, 3.0);
    EXPECT_TRUE(c.reached) << "phase " << phase;
    EXPECT_GT(c.closest, contact) << "phase " << phase;
    touched_without_prediction += cross(phase, 0.0).closest <= contact;
  }
  // Where people are only seen where they are, the robot stops in their way and is walked into.
  EXPECT_GT(touched_without_prediction, 0);
}

TEST(AvoidanceSupervisor, StartsAcrossAWalkersWayFromAStandstillOnlyWhenItGetsThrough) {
  // Standing 0.7 to 1.5 m short of the walker's line, at every phase of the walk: crossing from a standstill
  // takes the robot ~3.5 s, longer than the walker is away; a start into their way when they would come back
  // before it is through gets the robot walked into.
  const double contact = 0.25 + kPersonRadius;
  for (const double start_x : {1.0, 1.5, 1.8}) {
    for (int k = 0; k < 16; ++k) {
      const double phase = k * (8.0 / 0.9) / 16;
      const Crossing c = cross(phase, 3.0, start_x);
      EXPECT_TRUE(c.reached) << "start " << start_x << " phase " << phase;
      EXPECT_LT(c.time, 25.0) << "start " << start_x << " phase " << phase;
      EXPECT_GT(c.closest, contact) << "start " << start_x << " phase " << phase;
    }
  }
}

TEST(AvoidanceSupervisor, StoppedFarFromAWalkersWayItDrawsNearAndCrosses) {
  // Stopped 2.2 m or 1.5 m short of the walker's line (something stood in the way): driving on from there would
  // end standing in their lane, so the robot first draws near, as far as it may stand, then waits to cross.
  const double contact = 0.25 + kPersonRadius;
  for (const double start_x : {0.3, 1.0}) {
    for (int k = 0; k < 16; ++k) {
      const double phase = k * (8.0 / 0.9) / 16;
      const Crossing c = cross(phase, 3.0, start_x, 1.5);
      EXPECT_TRUE(c.reached) << "start " << start_x << " phase " << phase;
      EXPECT_LT(c.time, 30.0) << "start " << start_x << " phase " << phase;
      EXPECT_GT(c.closest, contact) << "start " << start_x << " phase " << phase;
    }
  }
}

TEST(AvoidanceSupervisor, WaitingForSomeoneWhoKeepsWalkingPastDoesNotTimeOut) {
  SupervisorParams params;
  params.follower.max_linear = 0.4;
  params.follower.max_linear_accel = 1.0;
  params.margin = 0.05;
  params.check_distance = 1.5;
  params.replan_timeout = 2.0;
  params.wait_time = 0.0;
  AvoidanceSupervisor sup(params);
  Path path;
  path.addSegment({0, 0}, {5, 0});
  sup.setPath(path);
  PlanarPose pose;
  // People walk across the path 0.9 m ahead one after the other, a metre apart: no moment to cross.
  bool waited = false;
  for (double t = 0; t < 12.0; t += 0.1) {
    Points2 seen, vel;
    for (int k = -20; k <= 20; ++k) {
      const double y = std::fmod(3.0 - 0.9 * t, 1.0) + k;
      if (std::abs(y) > 3.0) continue;
      for (int i = -3; i <= 3; ++i) {
        seen.emplace_back(0.9 - 0.2, y + 0.05 * i);
        vel.emplace_back(0.0, -0.9);
      }
    }
    sup.setObstacles(seen, vel);
    const SupervisorOutput out = sup.update(pose, t);
    ASSERT_NE(out.state, AvoidanceState::kFailed) << "t " << t;
    waited = waited || out.state == AvoidanceState::kReplanning;
    drive(pose, out.command, 0.1);
  }
  EXPECT_TRUE(waited);
  EXPECT_LT(pose.position.x(), 0.3);
  // The same wait for points that stand on the path gives up after replan_timeout.
  AvoidanceSupervisor blocked(params);
  blocked.setPath(path);
  blocked.setObstacles({Point2(0.8, 0.0)});
  AvoidanceState last = AvoidanceState::kIdle;
  for (double t = 0; t < 5.0; t += 0.1) last = blocked.update(PlanarPose{}, t).state;
  EXPECT_EQ(last, AvoidanceState::kFailed);
}
