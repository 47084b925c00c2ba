// Planner benchmarks: the tangent visibility planner ("ours") against grid A* and OMPL on the same worlds.
//   ThesisMap:     30 polygons in 10 m x 10 m (the thesis' scale), corner to corner
//   Vertices1000:  about 1,000 polygon vertices in 40 m x 40 m, corner to corner
//   Scaling/N:     ours alone on worlds of about N vertices (how time grows with the vertex count)
// Counters: length (m) and clearance (m) of the path, vertices of the world. OMPL runs with a 1 s budget,
// so its time is the budget and its length is what it reaches in that second.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>

#include "depth_polygon_nav/planning/grid_astar_planner.hpp"
#include "depth_polygon_nav/planning/ompl_planner.hpp"
#include "depth_polygon_nav/sim/random_world.hpp"
#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"

using namespace depth_polygon_nav;

namespace {

size_t vertexCount(const PlanRequest& r) {
  size_t n = 0;
  for (const auto& p : r.polygons) n += p.vertices.size();
  return n;
}

/// A world of about `vertices` vertices with a free start and goal in opposite corners.
PlanRequest world(size_t vertices, double extent, unsigned seed) {
  std::mt19937 rng(seed);
  RandomWorldOptions o;
  o.extent = extent;
  o.max_vertices = 12;
  o.radius = 0.2;
  o.min_size = 0.3;
  o.max_size = extent < 15.0 ? 1.2 : 2.0;
  o.polygons = static_cast<int>(vertices);  // trimmed below
  PlanRequest req = randomWorld(o, rng);
  Polygons kept;
  size_t n = 0;
  for (auto& p : req.polygons) {
    if (n >= vertices) break;
    n += p.vertices.size();
    kept.push_back(p);
  }
  req.polygons = kept;
  req.start = Point2(-0.5, -0.5);
  req.goal = Point2(extent + 0.5, extent + 0.5);
  return req;
}

PlanRequest thesisMap() {
  std::mt19937 rng(11);
  RandomWorldOptions o;
  o.polygons = 30;
  o.extent = 10.0;
  o.max_vertices = 8;
  o.min_size = 0.2;
  o.max_size = 0.9;
  o.radius = 0.2;
  PlanRequest req = randomWorld(o, rng);
  req.start = Point2(-0.5, -0.5);
  req.goal = Point2(10.5, 10.5);
  return req;
}

template <class Planner>
std::shared_ptr<Planner> make(std::map<std::string, std::string> params = {}) {
  auto p = std::make_shared<Planner>();
  p->initialize("bench", MapParameterSource(std::move(params)));
  return p;
}

void runPlanner(benchmark::State& state, const PlannerStrategy& planner, PlanRequest req) {
  PlanResult res;
  for (auto _ : state) {
    res = planner.plan(req);
    benchmark::DoNotOptimize(res.path.pieces.data());
  }
  if (res.status != PlanStatus::kOk) state.SkipWithError(("status " + toString(res.status)).c_str());
  state.counters["length"] = res.length;
  state.counters["clearance"] = res.clearance;
  state.counters["vertices"] = static_cast<double>(vertexCount(req));
  for (const char* k : {"circles", "states_closed", "entries_pushed", "segment_checks"})
    if (res.stats.count(k)) state.counters[k] = res.stats.at(k);
}

const PlanRequest& thesis() {
  static const PlanRequest r = thesisMap();
  return r;
}
const PlanRequest& big() {
  static const PlanRequest r = world(1000, 40.0, 5);
  return r;
}

void BM_ThesisMap__ours(benchmark::State& s) { runPlanner(s, *make<TangentVisibilityPlanner>(), thesis()); }
void BM_ThesisMap__grid_astar(benchmark::State& s) {
  runPlanner(s, *make<GridAStarPlanner>({{"resolution", "0.05"}}), thesis());
}
void ompl(benchmark::State& s, const std::string& name, const PlanRequest& base) {
  PlanRequest req = base;
  req.time_budget = 1.0;
  runPlanner(s, *make<OmplPlanner>({{"planner", name}}), req);
}
void BM_ThesisMap__ompl_rrtstar(benchmark::State& s) { ompl(s, "RRTstar", thesis()); }
void BM_ThesisMap__ompl_informedrrtstar(benchmark::State& s) { ompl(s, "InformedRRTstar", thesis()); }
void BM_ThesisMap__ompl_bitstar(benchmark::State& s) { ompl(s, "BITstar", thesis()); }
void BM_ThesisMap__ompl_prmstar(benchmark::State& s) { ompl(s, "PRMstar", thesis()); }
void BM_ThesisMap__ompl_rrtconnect(benchmark::State& s) { ompl(s, "RRTConnect", thesis()); }

void BM_Vertices1000__ours(benchmark::State& s) { runPlanner(s, *make<TangentVisibilityPlanner>(), big()); }
void BM_Vertices1000__grid_astar(benchmark::State& s) {
  runPlanner(s, *make<GridAStarPlanner>({{"resolution", "0.05"}}), big());
}
void BM_Vertices1000__ompl_rrtstar(benchmark::State& s) { ompl(s, "RRTstar", big()); }
void BM_Vertices1000__ompl_bitstar(benchmark::State& s) { ompl(s, "BITstar", big()); }

void BM_Scaling__ours(benchmark::State& s) {
  const size_t n = static_cast<size_t>(s.range(0));
  const double extent = 40.0 * std::sqrt(static_cast<double>(n) / 1000.0);
  runPlanner(s, *make<TangentVisibilityPlanner>(), world(n, extent, 5));
}

}  // namespace

BENCHMARK(BM_ThesisMap__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThesisMap__grid_astar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThesisMap__ompl_rrtstar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThesisMap__ompl_informedrrtstar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThesisMap__ompl_bitstar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThesisMap__ompl_prmstar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ThesisMap__ompl_rrtconnect)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Vertices1000__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Vertices1000__grid_astar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Vertices1000__ompl_rrtstar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Vertices1000__ompl_bitstar)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Scaling__ours)
    ->Arg(100)
    ->Arg(250)
    ->Arg(500)
    ->Arg(1000)
    ->Arg(2000)
    ->Arg(4000)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
