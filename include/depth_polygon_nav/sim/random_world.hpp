// Random planning problems for property tests, benchmarks and `dpn benchmark-planners random:N`: convex and
// concave polygons in either vertex order, point and segment obstacles, touching and overlapping pairs,
// collinear and duplicate vertices.
#pragma once

#include <random>

#include "depth_polygon_nav/planning/planner_strategy.hpp"

namespace depth_polygon_nav {

struct RandomWorldOptions {
  int polygons = 20;
  double extent = 10.0;  ///< obstacles are placed in [0, extent]^2
  double min_size = 0.2, max_size = 1.5;
  int max_vertices = 10;  ///< per polygon (before collinear/duplicate extras)
  double radius = 0.2;
  double safety_radius = 0.0;
  bool messy = true;        ///< add touching/overlapping pairs, degenerate obstacles, collinear/duplicate vertices
  int endpoint_tries = 50;  ///< attempts to draw a free start and goal (they may stay in collision)
};

PlanRequest randomWorld(const RandomWorldOptions& options, std::mt19937& rng);

}  // namespace depth_polygon_nav
