// The life of one navigation goal, without ROS: from accepted to an outcome (thesis 4.4.5 as a move_base
// action). Every goal carries an id, the Planner's plans and statuses name the goal they answer, and only
// those of the current goal count: a plan still on its way for the previous goal is neither driven nor counted
// as a failure of the next.
//
//   accepted ──the Planner answers──> planning ──its first path──> following <──> turning
//      │                                 │ max_plan_failures failed plans          (to the goal's yaw)
//      │                                 v
//      └──────────────> aborted (no path, start in collision, timeout, bad goal, tf)
//   any active phase ──> succeeded (the supervisor is done with a path of this goal)
//                    ──> preempted (cancelled, or replaced by a new goal)
//
// Before any goal was accepted every path counts (a Planner driven directly, without the action).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "depth_polygon_nav/avoidance/avoidance_supervisor.hpp"
#include "depth_polygon_nav/common/parameters.hpp"

namespace depth_polygon_nav {

enum class GoalPhase { kNone, kAccepted, kPlanning, kFollowing, kTurning, kSucceeded, kAborted, kPreempted };
std::string toString(GoalPhase p);

/// How a goal ended (phase succeeded, aborted or preempted) and why.
struct GoalOutcome {
  GoalPhase phase = GoalPhase::kNone;
  std::string goal_id;
  uint64_t sequence = 0;  ///< GoalLifecycle::sequence() of the goal when it ended
  std::string reason;
};

class GoalLifecycle {
 public:
  /// Failed plans in a row, before a first path, that abort a goal (>= 1; throws ParameterError otherwise).
  explicit GoalLifecycle(int max_plan_failures = 5);
  void setMaxPlanFailures(int n);
  /// `max_plan_failures` from `source` (`fallback` when it has none), checked as the constructor does.
  static int maxPlanFailuresFrom(const ParameterSource& source, int fallback);
  int maxPlanFailures() const { return max_plan_failures_; }

  /// A new goal, with its id (empty: one is made from a sequence number, "goal-<n>"). A goal still active is
  /// preempted by it: its outcome is returned. The id in use is id().
  std::optional<GoalOutcome> accept(const std::string& id);
  /// The current goal ends as preempted ("cancelled"); nullopt when none is active.
  std::optional<GoalOutcome> cancel(const std::string& reason = "cancelled");
  /// The current goal ends as aborted with `reason` (a goal tf cannot place, a bad goal); nullopt when none.
  std::optional<GoalOutcome> abort(const std::string& reason);

  /// Whether a path the Planner sent for `goal_id` is to be driven: one of the active goal (an empty one, a
  /// failed plan, is reported by its status instead), or any path before a goal was ever accepted.
  bool admitPath(const std::string& goal_id, bool empty);
  /// A plan status for `goal_id` ("ok" or a PlanStatus name, and its message). Failures count only for the
  /// active goal and only until its first path.
  void onPlanStatus(const std::string& goal_id, const std::string& status, const std::string& message);
  /// The outcome decided from the supervisor's state after a control step, or nullopt while the goal goes on:
  /// done with a path of this goal succeeds; failed (blocked without a plan for replan_timeout) or
  /// max_plan_failures failed plans abort.
  std::optional<GoalOutcome> update(AvoidanceState supervisor);

  bool active() const {
    return phase_ == GoalPhase::kAccepted || phase_ == GoalPhase::kPlanning || phase_ == GoalPhase::kFollowing ||
           phase_ == GoalPhase::kTurning;
  }
  GoalPhase phase() const { return phase_; }
  const std::string& id() const { return id_; }
  /// Counts accepted goals: an outcome reported later is checked against it (a new goal may have come between).
  uint64_t sequence() const { return sequence_; }
  bool hasPath() const { return have_path_; }
  int planFailures() const { return plan_failures_; }

 private:
  std::optional<GoalOutcome> end(GoalPhase phase, std::string reason);

  int max_plan_failures_;
  GoalPhase phase_ = GoalPhase::kNone;
  std::string id_;
  uint64_t sequence_ = 0;
  bool ever_accepted_ = false;  ///< from the first goal on only paths to the active goal count
  bool have_path_ = false;      ///< a path of the active goal arrived
  int plan_failures_ = 0;
  std::string last_failure_;  ///< "status: message" of the last failed plan
};

}  // namespace depth_polygon_nav
