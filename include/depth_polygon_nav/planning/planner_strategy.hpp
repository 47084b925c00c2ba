// Planner strategy (thesis ch. 4): a collision-free path for a disc robot of radius r among polygons.
// A path is collision-free when every point of it is at least r from every polygon. Outcomes are statuses,
// never exceptions: bad input gives invalid_input, a blocked start gives start_in_collision, and so on.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/planning/path.hpp"
#include "depth_polygon_nav/common/strategy.hpp"

namespace depth_polygon_nav {

enum class PlanStatus { kOk, kStartInCollision, kGoalInCollision, kNoPath, kInvalidInput, kTimeout };

/// "ok", "start_in_collision", ... (the names the tool and the messages use).
std::string toString(PlanStatus s);

struct PlanRequest {
  Polygons polygons;  ///< any vertex order, may be concave, touching, overlapping or degenerate
  Point2 start = Point2::Zero();
  Point2 goal = Point2::Zero();
  double radius = 0.0;         ///< robot radius r (m), >= 0
  double safety_radius = 0.0;  ///< safeguard radius r' (thesis 4.4.4); <= radius turns it off
  double time_budget = 1.0;    ///< seconds; planners stop and report timeout after it
  /// m; a goal farther than this from the start is invalid_input, a longer path found is no_path. Bounds
  /// the work after planning too (sampled poses, markers), which grows with the length.
  double max_path_length = 1000.0;
  bool collect_debug = false;  ///< fill PlanResult::circles / explored (for rviz markers)
};

struct Circle {
  Point2 center = Point2::Zero();
  double radius = 0.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kInvalidInput;
  Path path;
  double length = 0.0;
  double clearance = 0.0;               ///< smallest distance from the path to any polygon (m)
  std::string message;                  ///< why, when status is not ok
  std::map<std::string, double> stats;  ///< planner-specific counters (expanded states, time_ms, ...)
  std::vector<Circle> circles;          ///< with collect_debug: the grown vertex circles (tangent planner)
  std::vector<Segment> explored;        ///< with collect_debug: collision-free graph edges that were examined
};

class PlannerStrategy : public Strategy {
 public:
  virtual PlanResult plan(const PlanRequest& request) const = 0;

 protected:
  PlannerStrategy() = default;
};

}  // namespace depth_polygon_nav
