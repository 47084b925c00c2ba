// The settings of a planning request that do not belong to one planner: the robot disc, the tangent
// planner's safeguard, the time budget and the spacing of the published poses. Read by the Planner nodelet
// (parameter server and dynamic_reconfigure) and by `dpn plan` through the same from() + validate().
#pragma once

#include "depth_polygon_nav/common/parameters.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav {

struct PlannerSettings {
  double robot_radius = 0.2;        ///< m, the robot's disc
  double padding = 0.0;             ///< m added to robot_radius: the disc planned is robot_radius + padding
  double safety_radius = 0.0;       ///< m, safeguard r' (thesis 4.4.4); <= robot_radius turns it off
  double time_budget = 1.0;         ///< s per request
  double path_spacing = 0.05;       ///< m between poses of a sampled path
  double max_path_length = 1000.0;  ///< m; farther goals are invalid_input (bounds the poses published)

  /// Throws ParameterError naming the first field that is out of range.
  void validate() const;
  /// Keys as the fields; missing keys keep the defaults above. Validated.
  static PlannerSettings from(const ParameterSource& source);
  /// Copies radius (robot_radius + padding; a start nearer than that to an obstacle is escaped from:
  /// planning/start_escape.hpp), safety radius, time budget and
  /// max path length into a request.
  void applyTo(PlanRequest& request) const;
};

}  // namespace depth_polygon_nav
