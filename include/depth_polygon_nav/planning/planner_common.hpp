// Steps every planner shares: rejecting bad requests with a status, and filling length/clearance/time.
#pragma once

#include <chrono>
#include <optional>
#include <utility>

#include "depth_polygon_nav/planning/obstacle_field.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav::planning {

using Clock = std::chrono::steady_clock;

PlanResult makeResult(PlanStatus status, const std::string& message = "");
/// invalid_input for non-finite or absurd numbers (beyond kMaxCoordinate), a negative radius / budget, a goal
/// farther than max_path_length from the start; nullopt when the request is usable.
std::optional<PlanResult> rejectInput(const PlanRequest& request);
/// start_in_collision / goal_in_collision, or nullopt.
std::optional<PlanResult> rejectEndpoints(const PlanRequest& request, const ObstacleField& field);
/// Sets length, clearance (exact, over every edge) and stats["time_ms"] since t0; an ok path longer than
/// max_path_length becomes no_path.
void finishResult(PlanResult& result, const ObstacleField& field, const Point2& start, double max_path_length,
                  Clock::time_point t0);
double secondsSince(Clock::time_point t0);

/// The frame of every planner on a field it holds: rejects blocked ends with their status, answers
/// start == goal with an empty path, and otherwise lets `search(field, t0, result)` set the status and path;
/// then fills length, clearance and time. The request must have passed rejectInput.
template <class Search>
PlanResult planOn(const PlanRequest& request, const ObstacleField& field, Clock::time_point t0, Search&& search) {
  if (auto bad = rejectEndpoints(request, field)) return *bad;
  PlanResult result;
  if ((request.start - request.goal).norm() <= 1e-12)
    result.status = PlanStatus::kOk;
  else
    search(field, t0, result);
  finishResult(result, field, request.start, request.max_path_length, t0);
  return result;
}

/// The frame of every planner: rejects bad requests, builds the obstacle field and plans on it (planOn).
template <class Search>
PlanResult runPlanner(const PlanRequest& request, Search&& search) {
  const auto t0 = Clock::now();
  if (auto bad = rejectInput(request)) return *bad;
  const ObstacleField field(request.polygons, request.radius, {request.start, request.goal});
  return planOn(request, field, t0, std::forward<Search>(search));
}

}  // namespace depth_polygon_nav::planning
