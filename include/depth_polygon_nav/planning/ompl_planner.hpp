// Sampling-based baseline through OMPL: the same configuration space (clearance >= r) as a state validity
// checker, an exact segment test as motion validator (it cannot tunnel through thin obstacles), a planner
// chosen by name, the request's time budget and OMPL's path simplification. The result is a polyline.
#pragma once

#include <string>
#include <vector>

#include "depth_polygon_nav/planning/obstacle_field.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav {

class OmplPlanner : public PlannerStrategy {
 public:
  OmplPlanner() = default;
  PlanResult plan(const PlanRequest& request) const override;
  static const std::vector<std::string>& plannerNames();

 protected:
  /// Parameters: planner (RRTstar, PRMstar, BITstar, InformedRRTstar, RRTConnect; default RRTstar),
  /// simplify (bool, default true), margin (m around the problem, default 1.0), range (m, 0 = OMPL's).
  void onInitialize(const ParameterSource& params) override;

 private:
  void search(const PlanRequest& req, const ObstacleField& field, PlanResult& result) const;

  std::string planner_ = "RRTstar";
  bool simplify_ = true;
  double margin_ = 1.0;
  double range_ = 0.0;
};

}  // namespace depth_polygon_nav
