#include "depth_polygon_nav/planning/planner_settings.hpp"

#include <cmath>
#include <string>

namespace depth_polygon_nav {

namespace {
void require(bool ok, const char* name, const char* rule, double value) {
  if (!ok) throw ParameterError(std::string(name) + " must be " + rule + ", got " + std::to_string(value));
}
}  // namespace

void PlannerSettings::validate() const {
  require(std::isfinite(robot_radius) && robot_radius >= 0.0, "robot_radius", ">= 0", robot_radius);
  require(std::isfinite(padding) && padding >= 0.0, "padding", ">= 0", padding);
  require(std::isfinite(safety_radius) && safety_radius >= 0.0, "safety_radius", ">= 0", safety_radius);
  require(std::isfinite(time_budget) && time_budget > 0.0, "time_budget", "> 0", time_budget);
  require(std::isfinite(path_spacing) && path_spacing > 0.0, "path_spacing", "> 0", path_spacing);
  require(std::isfinite(max_path_length) && max_path_length > 0.0, "max_path_length", "> 0", max_path_length);
  // The poses of the longest path are what the nodelet publishes per plan: keep them a bounded number.
  require(max_path_length / path_spacing <= kMaxPathSamples, "max_path_length / path_spacing",
          ("<= " + std::to_string(kMaxPathSamples) + " poses").c_str(), max_path_length / path_spacing);
}

PlannerSettings PlannerSettings::from(const ParameterSource& source) {
  PlannerSettings s;
  s.robot_radius = source.get("robot_radius", s.robot_radius);
  s.padding = source.get("padding", s.padding);
  s.safety_radius = source.get("safety_radius", s.safety_radius);
  s.time_budget = source.get("time_budget", s.time_budget);
  s.path_spacing = source.get("path_spacing", s.path_spacing);
  s.max_path_length = source.get("max_path_length", s.max_path_length);
  s.validate();
  return s;
}

void PlannerSettings::applyTo(PlanRequest& request) const {
  request.radius = robot_radius + padding;
  request.safety_radius = safety_radius;
  request.time_budget = time_budget;
  request.max_path_length = max_path_length;
}

}  // namespace depth_polygon_nav
