#include "depth_polygon_nav/planning/planner_common.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace depth_polygon_nav {

std::string toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk:
      return "ok";
    case PlanStatus::kStartInCollision:
      return "start_in_collision";
    case PlanStatus::kGoalInCollision:
      return "goal_in_collision";
    case PlanStatus::kNoPath:
      return "no_path";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
    case PlanStatus::kTimeout:
      return "timeout";
  }
  return "invalid_input";
}

namespace planning {

PlanResult makeResult(PlanStatus status, const std::string& message) {
  PlanResult r;
  r.status = status;
  r.message = message;
  return r;
}

std::optional<PlanResult> rejectInput(const PlanRequest& request) {
  std::string bad = findBadInput(request.polygons, request.start, request.goal, request.radius);
  if (bad.empty() && !(std::abs(request.safety_radius) <= kMaxCoordinate)) {
    std::ostringstream os;
    os << "safety radius is not finite or beyond " << kMaxCoordinate << " m";
    bad = os.str();
  }
  if (bad.empty() && !(request.time_budget > 0.0)) bad = "time budget must be > 0";
  if (bad.empty() && !(request.max_path_length > 0.0)) bad = "max_path_length must be > 0";
  if (bad.empty() && (request.goal - request.start).norm() > request.max_path_length)
    bad = "goal is " + std::to_string((request.goal - request.start).norm()) + " m from the start, beyond " +
          "max_path_length " + std::to_string(request.max_path_length) + " m";
  if (bad.empty()) return std::nullopt;
  return makeResult(PlanStatus::kInvalidInput, bad);
}

std::optional<PlanResult> rejectEndpoints(const PlanRequest& request, const ObstacleField& field) {
  if (!field.pointFree(request.start, request.radius))
    return makeResult(PlanStatus::kStartInCollision, "start is closer than the robot radius to an obstacle");
  if (!field.pointFree(request.goal, request.radius))
    return makeResult(PlanStatus::kGoalInCollision, "goal is closer than the robot radius to an obstacle");
  return std::nullopt;
}

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void finishResult(PlanResult& result, const ObstacleField& field, const Point2& start, double max_path_length,
                  Clock::time_point t0) {
  if (result.status == PlanStatus::kOk) {
    result.length = result.path.length();
    if (!(result.length <= max_path_length)) {
      result = makeResult(PlanStatus::kNoPath, "the path found is " + std::to_string(result.length) +
                                                   " m long, beyond max_path_length " +
                                                   std::to_string(max_path_length) + " m");
      result.stats["time_ms"] = 1e3 * secondsSince(t0);
      return;
    }
    double c = std::numeric_limits<double>::infinity();
    for (const auto& piece : result.path.pieces) c = std::min(c, field.clearance(piece));
    if (result.path.empty()) c = field.clearance(start);
    result.clearance = c;
  }
  result.stats["time_ms"] = 1e3 * secondsSince(t0);
}

}  // namespace planning
}  // namespace depth_polygon_nav
