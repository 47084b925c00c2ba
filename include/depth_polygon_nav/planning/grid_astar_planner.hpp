// Grid A* (thesis 4.3.2, the costmap-style baseline): the polygons are rasterised into an occupancy grid,
// inflated by the robot radius plus half a cell diagonal (so that the straight moves between free cell
// centres are collision-free for radius r), and 8-connected A* finds the shortest cell path.
#pragma once

#include <chrono>

#include "depth_polygon_nav/planning/obstacle_field.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav {

class GridAStarPlanner : public PlannerStrategy {
 public:
  GridAStarPlanner() = default;
  PlanResult plan(const PlanRequest& request) const override;

 protected:
  /// Parameters: resolution (m, default 0.05), margin (m around the problem, default 1.0),
  /// max_cells (default 2e7; larger grids are refused as invalid_input).
  void onInitialize(const ParameterSource& params) override;

 private:
  void search(const PlanRequest& req, const ObstacleField& field, std::chrono::steady_clock::time_point t0,
              PlanResult& result) const;

  double resolution_ = 0.05;
  double margin_ = 1.0;
  double max_cells_ = 2e7;
};

}  // namespace depth_polygon_nav
