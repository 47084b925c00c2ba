// Planner benchmarks: the tangent visibility planner ("ours") against grid A* and OMPL on the same worlds.
//   ThesisMap:        30 polygons in 10 m x 10 m (the thesis' scale), corner to corner
//   Vertices1000:     about 1,000 polygon vertices in 40 m x 40 m, corner to corner
//   TangentFresh/N:   a fresh plan on a world of about N vertices at the same density (40 m x 40 m per 1,000
//                     vertices), corner to corner; "full" is the same search over the full tangent graph
//                     (every tangent of every expanded circle, visibility_pruning false)
//   Replan/N:         the same worlds, one frame after another, each moving or adding 1-3 polygons near the
//                     path: "ours" keeps field and graph between the frames, "fresh" plans every frame anew
//   TangentThesis/N:  a fresh plan on a random world of about N vertices at the thesis' density (30 polygons
//                     per 10 m x 10 m, as ThesisMap), corner to corner
//   TangentRooms/N:   a fresh plan on rooms and furniture (sim/rooms_world) of about N vertices, from the first
//                     room to the last
//   ReplanThesis/N, ReplanRooms/N: as Replan on those worlds, one polygon moved or added near the path per
//                     frame; "fresh" (every frame planned anew) is the anchor of "ours"
// Counters: length (m) and clearance (m) of the path, vertices of the world, the search's counters. Every
// "ours" outside Replan plans afresh each iteration (a repeated request would otherwise be all cache). OMPL
// runs with a 1 s budget, so its time is the budget and its length is what it reaches in that second.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>

#include "depth_polygon_nav/planning/grid_astar_planner.hpp"
#include "depth_polygon_nav/planning/obstacle_field.hpp"
#include "depth_polygon_nav/planning/ompl_planner.hpp"
#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"
#include "depth_polygon_nav/sim/random_world.hpp"
#include "depth_polygon_nav/sim/rooms_world.hpp"

using namespace depth_polygon_nav;

namespace {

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

/// The world of about n vertices at the density of Vertices1000.
PlanRequest densityWorld(size_t n) { return world(n, 40.0 * std::sqrt(static_cast<double>(n) / 1000.0), 5); }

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

/// A random world of about n vertices at the density of ThesisMap, corner to corner.
PlanRequest thesisDensityWorld(size_t n) {
  std::mt19937 rng(static_cast<unsigned>(n));
  RandomWorldOptions o;
  o.max_vertices = 8;
  o.min_size = 0.2;
  o.max_size = 0.9;
  o.radius = 0.2;
  o.polygons = std::max<int>(30, static_cast<int>(n / 6.5));  // about 6.5 vertices per polygon
  o.extent = 10.0 * std::sqrt(o.polygons / 30.0);
  PlanRequest req = randomWorld(o, rng);
  req.start = Point2(-0.5, -0.5);
  req.goal = Point2(o.extent + 0.5, o.extent + 0.5);
  return req;
}

PlanRequest roomsWorldOf(size_t n) {
  std::mt19937 rng(static_cast<unsigned>(n));
  return roomsWorld(roomsWorldOptionsFor(n), rng);
}

template <class Planner>
std::shared_ptr<Planner> make(std::map<std::string, std::string> params = {}) {
  auto p = std::make_shared<Planner>();
  p->initialize("bench", MapParameterSource(std::move(params)));
  return p;
}

std::shared_ptr<TangentVisibilityPlanner> freshTangent(std::map<std::string, std::string> params = {}) {
  params["incremental"] = "false";
  return make<TangentVisibilityPlanner>(params);
}

void report(benchmark::State& state, const PlanRequest& req, const PlanResult& res) {
  if (res.status != PlanStatus::kOk) state.SkipWithError(("status " + toString(res.status)).c_str());
  state.counters["length"] = res.length;
  state.counters["clearance"] = res.clearance;
  state.counters["vertices"] = static_cast<double>(vertexCount(req.polygons));
  for (const char* k : {"circles", "states_closed", "entries_pushed", "segment_checks", "lists_built"})
    if (res.stats.count(k)) state.counters[k] = res.stats.at(k);
}

void runPlanner(benchmark::State& state, const PlannerStrategy& planner, PlanRequest req) {
  PlanResult res;
  for (auto _ : state) {
    res = planner.plan(req);
    benchmark::DoNotOptimize(res.path.pieces.data());
  }
  report(state, req, res);
}

const PlanRequest& thesis() {
  static const PlanRequest r = thesisMap();
  return r;
}
const PlanRequest& big() {
  static const PlanRequest r = world(1000, 40.0, 5);
  return r;
}

void BM_ThesisMap__ours(benchmark::State& s) { runPlanner(s, *freshTangent(), thesis()); }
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

void BM_Vertices1000__ours(benchmark::State& s) { runPlanner(s, *freshTangent(), big()); }
void BM_Vertices1000__grid_astar(benchmark::State& s) {
  runPlanner(s, *make<GridAStarPlanner>({{"resolution", "0.05"}}), big());
}
void BM_Vertices1000__ompl_rrtstar(benchmark::State& s) { ompl(s, "RRTstar", big()); }
void BM_Vertices1000__ompl_bitstar(benchmark::State& s) { ompl(s, "BITstar", big()); }

void BM_TangentFresh__ours(benchmark::State& s) {
  runPlanner(s, *freshTangent(), densityWorld(static_cast<size_t>(s.range(0))));
}
void BM_TangentFresh__full(benchmark::State& s) {
  PlanRequest req = densityWorld(static_cast<size_t>(s.range(0)));
  req.time_budget = 60.0;  // the full graph needs seconds at 10,000 vertices
  runPlanner(s, *freshTangent({{"visibility_pruning", "false"}}), req);
}

/// Frames of a changing world: from the density world, each frame moves (0.2-0.8 m) or adds one to three
/// polygons within 2 m of the first frame's path, keeping start and goal free. Played forth and back, so that
/// every step between two consecutive frames is one frame's change.
std::vector<PlanRequest> makeFrames(const PlanRequest& base, int max_changes) {
  PlanRequest unhurried = base;
  unhurried.time_budget = 600.0;
  const PlanResult first = freshTangent()->plan(unhurried);
  Path line;
  line.addSegment(base.start, base.goal);
  const Points2 path = (first.path.empty() ? line : first.path).sample(0.5);
  std::mt19937 rng(static_cast<unsigned>(base.polygons.size()));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto nearPath = [&](const Box2& box) {
    for (const Point2& p : path)
      if (pointBoxDistance(p, box) < 2.0) return true;
    return false;
  };
  std::vector<PlanRequest> frames{base};
  while (frames.size() < 12) {
    PlanRequest next = frames.back();
    const int changes = 1 + static_cast<int>(max_changes * unit(rng)) % max_changes;
    for (int k = 0; k < changes; ++k) {
      if (unit(rng) < 0.5) {
        std::vector<size_t> near;
        for (size_t i = 0; i < next.polygons.size(); ++i) {
          Box2 box;
          for (const Point2& v : next.polygons[i].vertices) box.extend(v);
          if (box.valid() && nearPath(box)) near.push_back(i);
        }
        if (near.empty()) continue;
        const double step = 0.2 + 0.6 * unit(rng), a = 2.0 * M_PI * unit(rng);
        for (Point2& v : next.polygons[near[static_cast<size_t>(unit(rng) * near.size()) % near.size()]].vertices)
          v += step * Point2(std::cos(a), std::sin(a));
      } else {
        const Point2 at = path[static_cast<size_t>(unit(rng) * path.size()) % path.size()];
        const double size = 0.3 + 0.5 * unit(rng), a = 2.0 * M_PI * unit(rng);
        const Point2 c = at + (0.5 + unit(rng)) * Point2(std::cos(a), std::sin(a));
        Polygon p{static_cast<int>(100000 + frames.size() * 10 + k), {}};
        for (int j = 0; j < 5; ++j)
          p.vertices.push_back(c + size * Point2(std::cos(a + 2.0 * M_PI * j / 5), std::sin(a + 2.0 * M_PI * j / 5)));
        next.polygons.push_back(p);
      }
    }
    const ObstacleField field(next.polygons, next.radius);
    if (field.pointFree(next.start, next.radius) && field.pointFree(next.goal, next.radius)) frames.push_back(next);
  }
  for (size_t k = frames.size() - 2; k > 0; --k) frames.push_back(frames[k]);
  return frames;
}

enum class Worlds { kDensity, kThesis, kRooms };

const std::vector<PlanRequest>& frames(Worlds worlds, size_t n) {
  static std::map<std::pair<Worlds, size_t>, std::vector<PlanRequest>> cache;
  auto it = cache.find({worlds, n});
  if (it == cache.end()) {
    const PlanRequest base = worlds == Worlds::kDensity  ? densityWorld(n)
                             : worlds == Worlds::kThesis ? thesisDensityWorld(n)
                                                         : roomsWorldOf(n);
    it = cache.emplace(std::pair{worlds, n}, makeFrames(base, worlds == Worlds::kDensity ? 3 : 1)).first;
  }
  return it->second;
}

void replan(benchmark::State& state, const PlannerStrategy& planner, Worlds worlds = Worlds::kDensity) {
  const auto& fs = frames(worlds, static_cast<size_t>(state.range(0)));
  planner.plan(fs.front());  // the frame before the first one timed
  size_t k = 0;
  PlanResult res;
  double lists = 0.0;
  for (auto _ : state) {
    k = (k + 1) % fs.size();
    res = planner.plan(fs[k]);
    lists += res.stats.count("lists_built") ? res.stats.at("lists_built") : 0.0;
    benchmark::DoNotOptimize(res.path.pieces.data());
  }
  report(state, fs[k], res);
  state.counters["lists_built"] = lists / static_cast<double>(state.iterations());
}

void BM_Replan__ours(benchmark::State& s) { replan(s, *make<TangentVisibilityPlanner>()); }
void BM_Replan__fresh(benchmark::State& s) { replan(s, *freshTangent()); }

void BM_TangentThesis__ours(benchmark::State& s) {
  runPlanner(s, *freshTangent(), thesisDensityWorld(static_cast<size_t>(s.range(0))));
}
void BM_TangentRooms__ours(benchmark::State& s) {
  runPlanner(s, *freshTangent(), roomsWorldOf(static_cast<size_t>(s.range(0))));
}
void BM_ReplanThesis__ours(benchmark::State& s) { replan(s, *make<TangentVisibilityPlanner>(), Worlds::kThesis); }
void BM_ReplanThesis__fresh(benchmark::State& s) { replan(s, *freshTangent(), Worlds::kThesis); }
void BM_ReplanRooms__ours(benchmark::State& s) { replan(s, *make<TangentVisibilityPlanner>(), Worlds::kRooms); }
void BM_ReplanRooms__fresh(benchmark::State& s) { replan(s, *freshTangent(), Worlds::kRooms); }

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
BENCHMARK(BM_TangentFresh__ours)->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TangentFresh__full)->Arg(100)->Arg(300)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Replan__ours)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Replan__fresh)->Arg(1000)->Arg(3000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TangentThesis__ours)->Arg(1000)->Arg(4000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TangentRooms__ours)->Arg(1000)->Arg(4000)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplanThesis__ours)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplanThesis__fresh)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplanRooms__ours)->Arg(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReplanRooms__fresh)->Arg(10000)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
