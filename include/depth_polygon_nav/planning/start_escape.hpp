// A robot that stopped nearer to an obstacle than the disc the Planner plans (robot_radius + padding), but not
// nearer than its own radius, is not in collision: it backs straight away from the nearest obstacle point to
// where the planned disc fits and is planned from there, so no replan ever plans closer than the padding allows.
#pragma once

#include <optional>

#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav {

struct StartEscape {
  Point2 to;         ///< where the planned disc fits
  double clearance;  ///< of the straight way there, to every polygon (>= robot_radius)
};

/// The escape from `start`, or nothing: the start has the planned radius already, is nearer than robot_radius
/// to an obstacle (or inside one), or the way straight out is not clear by robot_radius or does not end clear
/// by the planned radius.
std::optional<StartEscape> startEscape(const Polygons& polygons, const Point2& start, double planned_radius,
                                       double robot_radius);

/// planner.plan(request), from the escape's end when the start needs one: the path then begins with the straight
/// way out (its length and clearance included).
PlanResult planWithEscape(const PlannerStrategy& planner, PlanRequest request, double robot_radius);

}  // namespace depth_polygon_nav
