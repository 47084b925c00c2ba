// Fuzz target: every planner (tangent visibility, OMPL, grid A*), constructed directly, on fuzzed worlds of a few
// polygons that touch, overlap, share edges, repeat vertices or lie on one line, at tiny, unit and huge scales.
// Promise checked: an ok path is accepted by the independent PathChecker and its length is the path's; a
// tangent planner that keeps its cache from input to input answers as the fresh one (same status, same
// length), so every input is also a change of the previous world.
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "depth_polygon_nav/planning/grid_astar_planner.hpp"
#include "depth_polygon_nav/planning/ompl_planner.hpp"
#include "depth_polygon_nav/planning/path_checker.hpp"
#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"
#include "fuzz_input.hpp"

using namespace depth_polygon_nav;

namespace {

/// A polygon of 1..6 vertices: a box on the grid (touching and shared edges are common), a triangle or a
/// free-form vertex list (collinear, repeated, self-touching vertices).
Polygon fuzzPolygon(fuzz::FuzzInput& in, double scale) {
  Polygon poly;
  const auto grid = [&] { return scale * in.range(-6, 6) * 0.5; };
  switch (in.byte() % 3) {
    case 0: {
      const double x0 = grid(), y0 = grid();
      const double w = scale * in.range(0, 4) * 0.5, h = scale * in.range(0, 4) * 0.5;
      poly.vertices = {Point2(x0, y0), Point2(x0 + w, y0), Point2(x0 + w, y0 + h), Point2(x0, y0 + h)};
      break;
    }
    default: {
      const int n = in.range(1, 6);
      for (int i = 0; i < n; ++i) {
        if (in.byte() % 4 == 0)
          poly.vertices.emplace_back(scale * in.real(-3, 3), scale * in.real(-3, 3));
        else
          poly.vertices.emplace_back(grid(), grid());
      }
      break;
    }
  }
  return poly;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::FuzzInput in(data, size);
  std::unique_ptr<PlannerStrategy> planner;
  MapParameterSource params;
  switch (in.byte() % 3) {
    case 0:
      planner = std::make_unique<TangentVisibilityPlanner>();
      params.set("safeguard", in.flag() ? "true" : "false");
      break;
    case 1:
      planner = std::make_unique<OmplPlanner>();
      params.set("planner", in.flag() ? "RRTConnect" : "PRM");
      break;
    default:
      planner = std::make_unique<GridAStarPlanner>();
      params.set("resolution", std::to_string(in.real(0.02, 0.5)));
      params.set("max_cells", "40000");  // keeps one run fast
      break;
  }
  static const double kScales[] = {1.0, 1.0, 1.0, 1e-4, 1e3};
  const double scale = kScales[in.byte() % 5];
  PlanRequest req;
  const int count = in.range(0, 5);
  for (int i = 0; i < count; ++i) {
    req.polygons.push_back(fuzzPolygon(in, scale));
    req.polygons.back().id = i;
  }
  if (count > 0 && in.byte() % 4 == 0) req.polygons.push_back(req.polygons.front());  // a duplicate obstacle
  req.start = Point2(scale * in.real(-4, 4), scale * in.real(-4, 4));
  req.goal = Point2(scale * in.real(-4, 4), scale * in.real(-4, 4));
  if (in.byte() % 8 == 0) req.goal = req.start;
  req.radius = in.byte() % 8 == 0 ? in.nasty(0, 1) : scale * in.real(0, 0.6);
  req.safety_radius = in.flag() ? 0.0 : req.radius * in.real(1, 3);
  req.time_budget = 0.05;

  fuzz::allowRefusal([&] {
    planner->initialize("planner", params);
    const PlanResult result = planner->plan(req);
    if (dynamic_cast<TangentVisibilityPlanner*>(planner.get())) {
      static std::unique_ptr<TangentVisibilityPlanner> incremental[2];
      const bool safeguard = params.get("safeguard", true);
      auto& kept = incremental[safeguard];
      if (!kept) {
        kept = std::make_unique<TangentVisibilityPlanner>();
        const std::map<std::string, std::string> values{{"safeguard", safeguard ? "true" : "false"}};
        kept->initialize("incremental", MapParameterSource(values));
      }
      const PlanResult again = kept->plan(req);
      // Budgets may run out on either side; every other answer must agree.
      const bool comparable = result.status != PlanStatus::kTimeout && again.status != PlanStatus::kTimeout;
      if (comparable &&
          (again.status != result.status || !(std::abs(again.length - result.length) <= 1e-9 * (1.0 + result.length))))
        fuzz::fuzzFail("incremental plan differs: " + toString(again.status) + " " + std::to_string(again.length) +
                       " vs " + toString(result.status) + " " + std::to_string(result.length));
    }
    if (result.status != PlanStatus::kOk) return;
    const PathCheckReport report = PathChecker(req.polygons).check(result.path, req.start, req.goal, req.radius);
    if (!report.valid) fuzz::fuzzFail(planner->name() + " ok path rejected by the checker: " + report.problem);
    if (!(std::abs(result.length - result.path.length()) <= 1e-6 * (1.0 + result.length)))
      fuzz::fuzzFail("reported length is not the path's length");
  });
  return 0;
}
