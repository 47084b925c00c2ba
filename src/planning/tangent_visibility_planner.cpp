#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"

#include "depth_polygon_nav/planning/planner_common.hpp"
#include "depth_polygon_nav/planning/tangent_graph.hpp"
#include "depth_polygon_nav/planning/tangent_search.hpp"

namespace depth_polygon_nav {

namespace {
constexpr double kEps = 1e-9;
}  // namespace

/// What a plan leaves for the next: the field and, per attempt (grown circles, plain circles), the graph.
struct TangentVisibilityPlanner::Cache {
  std::unique_ptr<ObstacleField> field;
  std::unique_ptr<TangentGraph> graphs[2];
  double radius = -1.0, safety = -1.0;

  /// Makes the cache hold the request's world; reports whether it followed a change (rather than starting).
  /// `keep`: the cache outlives this plan.
  bool follow(const PlanRequest& req, bool keep) {
    const Points2 ends{req.start, req.goal};
    if (field && req.radius == radius && req.safety_radius == safety) {
      const FieldChange change = field->update(req.polygons, ends);
      for (auto& g : graphs)
        if (g) g->update(change);
      return true;
    }
    for (auto& g : graphs) g.reset();
    field = std::make_unique<ObstacleField>(req.polygons, req.radius, ends, keep);
    radius = req.radius;
    safety = req.safety_radius;
    return false;
  }
  TangentGraph& graph(int attempt, const PlanRequest& req, bool pruning) {
    auto& g = graphs[attempt];
    if (!g) g = std::make_unique<TangentGraph>(*field, req.radius, attempt == 0 ? req.safety_radius : 0.0, pruning);
    return *g;
  }
};

TangentVisibilityPlanner::TangentVisibilityPlanner() = default;
TangentVisibilityPlanner::~TangentVisibilityPlanner() = default;

void TangentVisibilityPlanner::onInitialize(const ParameterSource& params) {
  safeguard_ = params.get("safeguard", true);
  incremental_ = params.get("incremental", true);
  pruning_ = params.get("visibility_pruning", true);
  std::lock_guard<std::mutex> lock(cache_mutex_);
  cache_.reset();
}

PlanResult TangentVisibilityPlanner::plan(const PlanRequest& req) const {
  const auto t0 = planning::Clock::now();
  if (auto bad = planning::rejectInput(req)) return *bad;
  std::unique_lock<std::mutex> lock(cache_mutex_, std::defer_lock);
  if (!incremental_ || !lock.try_lock()) {
    Cache fresh;
    return planWith(fresh, req, t0);
  }
  if (!cache_) cache_ = std::make_unique<Cache>();
  try {
    return planWith(*cache_, req, t0);
  } catch (...) {
    cache_.reset();  // half-updated: start afresh next time
    throw;
  }
}

PlanResult TangentVisibilityPlanner::planWith(Cache& cache, const PlanRequest& req,
                                              planning::Clock::time_point t0) const {
  const bool followed = cache.follow(req, &cache == cache_.get());
  return planning::planOn(req, *cache.field, t0,
                          [&](const ObstacleField& field, planning::Clock::time_point t0, PlanResult& result) {
                            const bool grow = safeguard_ && req.safety_radius > req.radius + kEps;
                            for (int attempt = grow ? 0 : 1; attempt < 2; ++attempt) {
                              TangentGraph& graph = cache.graph(attempt, req, pruning_);
                              result = PlanResult();
                              if (req.collect_debug) result.circles = graph.allCircles();
                              TangentSearch search(field, graph, req, t0);
                              result.status = search.run(result);
                              result.stats["safeguard"] = attempt == 0 ? 1.0 : 0.0;
                              result.stats["incremental"] = followed ? 1.0 : 0.0;
                              if (result.status != PlanStatus::kNoPath) break;
                            }
                            if (result.status == PlanStatus::kNoPath)
                              result.message = "no collision-free path between start and goal";
                            if (result.status == PlanStatus::kTimeout) result.message = "time budget exhausted";
                          });
}

}  // namespace depth_polygon_nav
