// Tangent visibility planner (thesis 4.4): the exact shortest path for a disc robot among polygons.
//
// The configuration space boundary is made of the polygon edges pushed out by r and arcs of radius r around
// convex vertices, so a shortest path consists of common tangents of those vertex circles (outer and inner),
// tangents from start and goal, and arcs along the circles joining them (4.4.3). A* (eq. 4.3-4.5) runs over
// "arrived on circle c along tangent t" states with the Euclidean heuristic. Tangents and arcs are
// collision-checked lazily, when A* pops them, which keeps the result exact while checking only the edges
// whose cost bound is below the optimum.
//
// Safeguard (4.4.4): with safety_radius r' > r every vertex circle grows to r', r'/2, r'/4, ... (down to r),
// the first radius at which the grown circle keeps distance r from every other obstacle. Every arc keeps its
// own radius, and every piece is still checked against radius r. When the grown circles leave no path the
// planner retries with radius r everywhere.
#pragma once

#include "depth_polygon_nav/planning/obstacle_field.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav {

class TangentVisibilityPlanner : public PlannerStrategy {
 public:
  TangentVisibilityPlanner() = default;
  PlanResult plan(const PlanRequest& request) const override;

 protected:
  /// Parameters: safeguard (bool, default true): use PlanRequest::safety_radius.
  void onInitialize(const ParameterSource& params) override;

 private:
  bool safeguard_ = true;
};

}  // namespace depth_polygon_nav
