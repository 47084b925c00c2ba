#include "depth_polygon_nav/avoidance/goal_lifecycle.hpp"

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

std::string toString(GoalPhase p) {
  switch (p) {
    case GoalPhase::kNone:
      return "none";
    case GoalPhase::kAccepted:
      return "accepted";
    case GoalPhase::kPlanning:
      return "planning";
    case GoalPhase::kFollowing:
      return "following";
    case GoalPhase::kTurning:
      return "turning";
    case GoalPhase::kSucceeded:
      return "succeeded";
    case GoalPhase::kAborted:
      return "aborted";
    case GoalPhase::kPreempted:
      return "preempted";
  }
  return "unknown";
}

namespace {
int checkedMaxPlanFailures(int n) {
  if (n < 1) throw ParameterError("max_plan_failures must be >= 1, got " + std::to_string(n));
  return n;
}
}  // namespace

GoalLifecycle::GoalLifecycle(int max_plan_failures) : max_plan_failures_(checkedMaxPlanFailures(max_plan_failures)) {}

void GoalLifecycle::setMaxPlanFailures(int n) { max_plan_failures_ = checkedMaxPlanFailures(n); }

int GoalLifecycle::maxPlanFailuresFrom(const ParameterSource& source, int fallback) {
  return checkedMaxPlanFailures(source.get("max_plan_failures", fallback));
}

std::optional<GoalOutcome> GoalLifecycle::accept(const std::string& id) {
  std::optional<GoalOutcome> previous = end(GoalPhase::kPreempted, "preempted by a new goal");
  ++sequence_;
  id_ = id.empty() ? "goal-" + std::to_string(sequence_) : id;
  phase_ = GoalPhase::kAccepted;
  ever_accepted_ = true;
  have_path_ = false;
  plan_failures_ = 0;
  last_failure_.clear();
  return previous;
}

std::optional<GoalOutcome> GoalLifecycle::cancel(const std::string& reason) {
  return end(GoalPhase::kPreempted, reason);
}

std::optional<GoalOutcome> GoalLifecycle::abort(const std::string& reason) { return end(GoalPhase::kAborted, reason); }

std::optional<GoalOutcome> GoalLifecycle::end(GoalPhase phase, std::string reason) {
  if (!active()) return std::nullopt;
  phase_ = phase;
  return GoalOutcome{phase, id_, sequence_, std::move(reason)};
}

bool GoalLifecycle::admitPath(const std::string& goal_id, bool empty) {
  if (!ever_accepted_) return true;
  if (!active() || empty || goal_id != id_) return false;
  have_path_ = true;
  plan_failures_ = 0;
  if (phase_ == GoalPhase::kAccepted || phase_ == GoalPhase::kPlanning) phase_ = GoalPhase::kFollowing;
  return true;
}

void GoalLifecycle::onPlanStatus(const std::string& goal_id, const std::string& status, const std::string& message) {
  if (!active() || goal_id != id_) return;
  if (phase_ == GoalPhase::kAccepted) phase_ = GoalPhase::kPlanning;
  // Once a path is driven, the supervisor handles failed replans (it keeps the path; replan_timeout).
  if (have_path_ || status == "ok") return;
  ++plan_failures_;
  last_failure_ = status + (message.empty() ? "" : ": " + message);
}

std::optional<GoalOutcome> GoalLifecycle::update(AvoidanceState supervisor) {
  if (!active()) return std::nullopt;
  if (have_path_ && supervisor == AvoidanceState::kDone) return end(GoalPhase::kSucceeded, "goal reached");
  if (supervisor == AvoidanceState::kFailed)
    return end(GoalPhase::kAborted, "timeout: blocked without a new plan for replan_timeout");
  if (!have_path_ && plan_failures_ >= max_plan_failures_) {
    const bool in_collision = last_failure_.rfind("start_in_collision", 0) == 0;
    return end(GoalPhase::kAborted, std::string(in_collision ? "start in collision" : "no path") + " after " +
                                        std::to_string(plan_failures_) + " plans (" + last_failure_ + ")");
  }
  if (!have_path_) return std::nullopt;
  switch (supervisor) {
    case AvoidanceState::kTurning:
      phase_ = GoalPhase::kTurning;
      break;
    case AvoidanceState::kBlocked:
    case AvoidanceState::kReplanning:  // stopped, waiting for a new plan
      phase_ = GoalPhase::kPlanning;
      break;
    default:
      phase_ = GoalPhase::kFollowing;
      break;
  }
  return std::nullopt;
}

}  // namespace depth_polygon_nav
