// GoalLifecycle without ROS: which plans count for which goal, and how a goal ends.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "depth_polygon_nav/avoidance/goal_lifecycle.hpp"
#include "depth_polygon_nav/common/errors.hpp"

using namespace depth_polygon_nav;

namespace {

using Values = std::map<std::string, std::string>;

TEST(GoalLifecycle, AFailedPlanOfThePreviousGoalDoesNotCountAgainstTheNext) {
  GoalLifecycle goals(2);
  goals.accept("a");
  goals.onPlanStatus("a", "no_path", "walled in");
  goals.accept("b");
  // Statuses of "a" still on their way when "b" came: not b's.
  goals.onPlanStatus("a", "no_path", "walled in");
  goals.onPlanStatus("a", "no_path", "walled in");
  EXPECT_EQ(goals.planFailures(), 0);
  EXPECT_FALSE(goals.update(AvoidanceState::kIdle));
  EXPECT_TRUE(goals.active());
  goals.onPlanStatus("b", "no_path", "");
  EXPECT_EQ(goals.planFailures(), 1);
  EXPECT_FALSE(goals.update(AvoidanceState::kIdle));
}

TEST(GoalLifecycle, APathOfAnEarlierGoalIsNotDriven) {
  GoalLifecycle goals;
  goals.accept("a");
  goals.accept("b");
  EXPECT_FALSE(goals.admitPath("a", false));
  EXPECT_FALSE(goals.hasPath());
  EXPECT_EQ(goals.phase(), GoalPhase::kAccepted);
  EXPECT_TRUE(goals.admitPath("b", false));
  EXPECT_TRUE(goals.hasPath());
  EXPECT_EQ(goals.phase(), GoalPhase::kFollowing);
  // A done supervisor ends b only once a path of b arrived (checked below without one).
  const auto done = goals.update(AvoidanceState::kDone);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->phase, GoalPhase::kSucceeded);
  EXPECT_EQ(done->goal_id, "b");
  // After the goal ended nothing is driven, not even its own late replans.
  EXPECT_FALSE(goals.admitPath("b", false));
}

TEST(GoalLifecycle, DoneWithoutAPathOfThisGoalIsNotSuccess) {
  GoalLifecycle goals;
  goals.accept("a");
  EXPECT_FALSE(goals.update(AvoidanceState::kDone));  // the previous goal's arrival
  EXPECT_TRUE(goals.active());
}

TEST(GoalLifecycle, MaxPlanFailuresInARowBeforeAFirstPathAbort) {
  GoalLifecycle goals(3);
  goals.accept("a");
  goals.onPlanStatus("a", "no_path", "");
  EXPECT_EQ(goals.phase(), GoalPhase::kPlanning);
  goals.onPlanStatus("a", "ok", "");  // an ok status alone is no path and no failure
  goals.onPlanStatus("a", "no_path", "");
  EXPECT_FALSE(goals.update(AvoidanceState::kIdle));
  goals.onPlanStatus("a", "start_in_collision", "the robot stands in polygon 4");
  const auto out = goals.update(AvoidanceState::kIdle);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->phase, GoalPhase::kAborted);
  EXPECT_EQ(out->goal_id, "a");
  EXPECT_EQ(out->reason, "start in collision after 3 plans (start_in_collision: the robot stands in polygon 4)");
  EXPECT_FALSE(goals.active());
  EXPECT_FALSE(goals.update(AvoidanceState::kIdle));  // reported once
}

TEST(GoalLifecycle, FailedReplansAfterAFirstPathAreTheSupervisors) {
  GoalLifecycle goals(1);
  goals.accept("a");
  EXPECT_TRUE(goals.admitPath("a", false));
  goals.onPlanStatus("a", "no_path", "");
  goals.onPlanStatus("a", "no_path", "");
  EXPECT_FALSE(goals.update(AvoidanceState::kReplanning));
  EXPECT_EQ(goals.phase(), GoalPhase::kPlanning);
  const auto out = goals.update(AvoidanceState::kFailed);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->phase, GoalPhase::kAborted);
  EXPECT_NE(out->reason.find("timeout"), std::string::npos) << out->reason;
}

TEST(GoalLifecycle, ANewGoalPreemptsTheActiveOne) {
  GoalLifecycle goals;
  EXPECT_FALSE(goals.accept("a"));
  const uint64_t first = goals.sequence();
  const auto preempted = goals.accept("b");
  ASSERT_TRUE(preempted);
  EXPECT_EQ(preempted->phase, GoalPhase::kPreempted);
  EXPECT_EQ(preempted->goal_id, "a");
  EXPECT_EQ(preempted->sequence, first);
  EXPECT_EQ(preempted->reason, "preempted by a new goal");
  EXPECT_EQ(goals.id(), "b");
  EXPECT_GT(goals.sequence(), first);
}

TEST(GoalLifecycle, CancelEndsTheGoalOnce) {
  GoalLifecycle goals;
  EXPECT_FALSE(goals.cancel());  // nothing to cancel
  goals.accept("a");
  EXPECT_TRUE(goals.admitPath("a", false));
  EXPECT_FALSE(goals.update(AvoidanceState::kTurning));
  EXPECT_EQ(goals.phase(), GoalPhase::kTurning);
  const auto out = goals.cancel();
  ASSERT_TRUE(out);
  EXPECT_EQ(out->phase, GoalPhase::kPreempted);
  EXPECT_EQ(out->reason, "cancelled");
  EXPECT_FALSE(goals.cancel());
  EXPECT_FALSE(goals.update(AvoidanceState::kDone));  // a cancelled goal does not succeed afterwards
  EXPECT_FALSE(goals.accept("b"));                    // nothing active left to preempt
}

TEST(GoalLifecycle, PathsCountBeforeAnyGoalButEmptyOnesNotWithAGoal) {
  GoalLifecycle goals;
  EXPECT_TRUE(goals.admitPath("", false));  // a Planner driven directly
  EXPECT_TRUE(goals.admitPath("/planner/goal-3", true));
  EXPECT_EQ(goals.phase(), GoalPhase::kNone);
  goals.accept("a");
  EXPECT_FALSE(goals.admitPath("a", true));  // a failed plan: its status counts, the path does not
  EXPECT_FALSE(goals.hasPath());
  EXPECT_FALSE(goals.admitPath("", false));
}

TEST(GoalLifecycle, GoalsWithoutAnIdGetOneOfTheirOwn) {
  GoalLifecycle goals;
  goals.accept("");
  const std::string first = goals.id();
  EXPECT_FALSE(first.empty());
  goals.accept("");
  EXPECT_NE(goals.id(), first);
  EXPECT_TRUE(goals.admitPath(goals.id(), false));
}

TEST(GoalLifecycle, AbortNamesTheReason) {
  GoalLifecycle goals;
  EXPECT_FALSE(goals.abort("tf"));
  goals.accept("a");
  const auto out = goals.abort("bad goal: no frame");
  ASSERT_TRUE(out);
  EXPECT_EQ(out->phase, GoalPhase::kAborted);
  EXPECT_EQ(out->reason, "bad goal: no frame");
  EXPECT_EQ(toString(goals.phase()), "aborted");
}

TEST(GoalLifecycle, MaxPlanFailuresMustBePositive) {
  EXPECT_THROW(GoalLifecycle(0), ParameterError);
  GoalLifecycle goals;
  EXPECT_THROW(goals.setMaxPlanFailures(-1), ParameterError);
  EXPECT_EQ(goals.maxPlanFailures(), 5);
  MapParameterSource bad(Values{{"max_plan_failures", "0"}});
  try {
    GoalLifecycle::maxPlanFailuresFrom(bad, 5);
    FAIL() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("max_plan_failures"), std::string::npos);
  }
  EXPECT_EQ(GoalLifecycle::maxPlanFailuresFrom(MapParameterSource(Values{{"max_plan_failures", "7"}}), 5), 7);
  EXPECT_EQ(GoalLifecycle::maxPlanFailuresFrom(NoParameters(), 4), 4);
}

}  // namespace
