// Tangent visibility planner (thesis 4.4): the exact shortest path for a disc robot among polygons.
//
// The configuration space boundary is made of the polygon edges pushed out by r and arcs of radius r around
// convex vertices, so a shortest path consists of common tangents of those vertex circles (outer and inner),
// tangents from start and goal, and arcs along the circles joining them (4.4.3). A* (eq. 4.3-4.5) with the
// Euclidean heuristic runs over "arrived on circle c along tangent t" states (TangentSearch); the tangents
// of a circle are generated when A* first expands it, only towards what its visibility horizon does not rule
// out, and checked when popped (TangentGraph). Every answer stays exact: pruning drops only tangents the
// exact segment test would reject.
//
// Safeguard (4.4.4): with safety_radius r' > r every vertex circle grows to r', r'/2, r'/4, ... (down to r),
// the first radius at which the grown circle keeps distance r from every other obstacle. Every arc keeps its
// own radius, and every piece is still checked against radius r. When the grown circles leave no path the
// planner retries with radius r everywhere.
//
// Incremental planning: the planner keeps its obstacle field and tangent graphs between plans. A request
// whose polygons mostly equal the previous one's (vertex for vertex, in any order) updates the field, and
// the graph drops only what the changed polygons touch; the result is the one a fresh plan gives. A
// change of radius, safety radius or a grown-out map starts afresh. Concurrent plan() calls are safe: one
// uses the cache, the others plan afresh.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>

#include "depth_polygon_nav/planning/obstacle_field.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav {

class TangentVisibilityPlanner : public PlannerStrategy {
 public:
  TangentVisibilityPlanner();
  ~TangentVisibilityPlanner() override;
  PlanResult plan(const PlanRequest& request) const override;

 protected:
  /// Parameters: safeguard (bool, default true): use PlanRequest::safety_radius; incremental (bool, default
  /// true): keep field and graph between plans; visibility_pruning (bool, default true): false generates
  /// every tangent of every expanded circle (the reference the pruned search is tested against).
  void onInitialize(const ParameterSource& params) override;

 private:
  struct Cache;
  PlanResult planWith(Cache& cache, const PlanRequest& request, std::chrono::steady_clock::time_point t0) const;

  bool safeguard_ = true;
  bool incremental_ = true;
  bool pruning_ = true;
  mutable std::mutex cache_mutex_;
  mutable std::unique_ptr<Cache> cache_;
};

}  // namespace depth_polygon_nav
