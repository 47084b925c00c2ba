// Tangent planner shortcuts against the plain computation they stand for: incremental replanning against a
// fresh plan of every frame, the visibility-pruned graph against the full one (every tangent of every
// expanded circle), and an updated obstacle field against one built afresh. Worlds and changes are random;
// every path is held to the independent PathChecker.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include "depth_polygon_nav/planning/obstacle_field.hpp"
#include "depth_polygon_nav/planning/path_checker.hpp"
#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"
#include "depth_polygon_nav/sim/random_world.hpp"
#include "depth_polygon_nav/sim/rooms_world.hpp"

using namespace depth_polygon_nav;

namespace {

std::unique_ptr<TangentVisibilityPlanner> tangent(std::map<std::string, std::string> params = {}) {
  auto p = std::make_unique<TangentVisibilityPlanner>();
  p->initialize("planner", MapParameterSource(std::move(params)));
  return p;
}

std::unique_ptr<TangentVisibilityPlanner> fresh() { return tangent({{"incremental", "false"}}); }

void expectSameResult(const PlanResult& got, const PlanResult& want, const std::string& what) {
  ASSERT_EQ(toString(got.status), toString(want.status)) << what << ": " << got.message;
  if (want.status == PlanStatus::kOk) {
    EXPECT_NEAR(got.length, want.length, 1e-9 * std::max(1.0, want.length)) << what;
  }
}

void expectChecked(const PlanRequest& req, const PlanResult& res, const std::string& what) {
  if (res.status != PlanStatus::kOk) return;
  const auto rep = PathChecker(req.polygons).check(res.path, req.start, req.goal, req.radius);
  EXPECT_TRUE(rep.valid) << what << ": " << rep.problem;
}

/// A random world with start and goal in opposite corners, so that the search crosses it.
PlanRequest spreadWorld(std::mt19937& rng, int polygons, double extent, double radius, double safety) {
  RandomWorldOptions o;
  o.polygons = polygons;
  o.extent = extent;
  o.radius = radius;
  o.safety_radius = safety;
  o.max_size = 1.5;
  PlanRequest req = randomWorld(o, rng);
  req.start = Point2(-0.6, -0.6);
  req.goal = Point2(extent + 0.6, extent + 0.6);
  req.time_budget = 30.0;
  return req;
}

Polygon randomPolygon(std::mt19937& rng, double extent, int id) {
  RandomWorldOptions o;
  o.polygons = 1;
  o.extent = extent;
  o.max_size = 1.5;
  Polygon p = randomWorld(o, rng).polygons.front();
  p.id = id;
  return p;
}

/// One frame of a changing world: a few polygons move (a little or far), appear, vanish, change shape or are
/// duplicated; the list may be reordered and the robot may move on.
void changeFrame(PlanRequest& req, std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto pick = [&]() { return std::uniform_int_distribution<size_t>(0, req.polygons.size() - 1)(rng); };
  const int changes = std::uniform_int_distribution<int>(1, 3)(rng);
  for (int k = 0; k < changes; ++k) {
    const double what = unit(rng);
    if (req.polygons.empty() || what < 0.25) {
      req.polygons.push_back(randomPolygon(rng, extent, static_cast<int>(req.polygons.size()) + 1000));
    } else if (what < 0.45) {
      req.polygons.erase(req.polygons.begin() + static_cast<long>(pick()));
    } else if (what < 0.75) {
      const double step = unit(rng) < 0.7 ? 0.3 : extent / 3.0;
      const Point2 d = step * Point2(unit(rng) - 0.5, unit(rng) - 0.5);
      for (auto& v : req.polygons[pick()].vertices) v += d;
    } else if (what < 0.85) {
      auto& v = req.polygons[pick()].vertices;
      if (!v.empty()) v[std::uniform_int_distribution<size_t>(0, v.size() - 1)(rng)] += Point2(0.05, -0.03);
    } else if (what < 0.92) {
      req.polygons.push_back(req.polygons[pick()]);
    } else {
      std::shuffle(req.polygons.begin(), req.polygons.end(), rng);
    }
  }
  if (unit(rng) < 0.5) req.start += 0.3 * (req.goal - req.start).normalized();
}

TEST(TangentIncremental, ReplansEqualFreshPlansOverRandomSequencesOfChanges) {
  std::mt19937 rng(31);
  const auto reference = fresh();
  int compared = 0, ok = 0;
  double built_incremental = 0.0, built_fresh = 0.0;
  for (int sequence = 0; sequence < 36; ++sequence) {
    const double extent = std::uniform_real_distribution<double>(8.0, 25.0)(rng);
    const int polygons = std::uniform_int_distribution<int>(15, 90)(rng);
    const double r = sequence % 6 == 0 ? 0.0 : std::uniform_real_distribution<double>(0.05, 0.35)(rng);
    const double safety = sequence % 3 == 1 ? 2.5 * r : 0.0;
    PlanRequest req = spreadWorld(rng, polygons, extent, r, safety);
    const auto incremental = tangent();
    for (int frame = 0; frame < 10; ++frame) {
      const std::string what = "sequence " + std::to_string(sequence) + " frame " + std::to_string(frame);
      const PlanResult got = incremental->plan(req);
      const PlanResult want = reference->plan(req);
      expectSameResult(got, want, what);
      expectChecked(req, got, what);
      if (frame > 0 && got.stats.count("lists_built")) {
        built_incremental += got.stats.at("lists_built");
        built_fresh += want.stats.at("lists_built");
      }
      ++compared;
      ok += got.status == PlanStatus::kOk;
      changeFrame(req, rng, extent);
    }
  }
  EXPECT_GT(ok, compared / 2);
  // The point of it: a replan builds a fraction of the lists a fresh plan does.
  EXPECT_LT(built_incremental, 0.5 * built_fresh);
  std::cout << compared << " frames, " << ok << " ok; lists built: replans " << built_incremental << ", fresh "
            << built_fresh << "\n";
}

/// One small change near the last path: a polygon within 1.5 m of it moves by up to 0.4 m, or a small one
/// appears beside it. False when the change would put start or goal in collision (then nothing changed).
bool changeNearPath(PlanRequest& req, const Path& path, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Path line;
  line.addSegment(req.start, req.goal);
  const Points2 along = (path.empty() ? line : path).sample(0.3);
  const Point2 at = along[static_cast<size_t>(unit(rng) * along.size()) % along.size()];
  PlanRequest next = req;
  if (unit(rng) < 0.6) {
    std::vector<size_t> near;
    for (size_t i = 0; i < next.polygons.size(); ++i)
      if ((next.polygons[i].vertices.front() - at).norm() < 1.5) near.push_back(i);
    if (near.empty()) return false;
    const double step = 0.4 * unit(rng), a = 2.0 * M_PI * unit(rng);
    for (Point2& v : next.polygons[near[static_cast<size_t>(unit(rng) * near.size()) % near.size()]].vertices)
      v += step * Point2(std::cos(a), std::sin(a));
  } else {
    const double size = 0.05 + 0.3 * unit(rng), a = 2.0 * M_PI * unit(rng);
    const Point2 c = at + (0.3 + unit(rng)) * Point2(std::cos(a), std::sin(a));
    Polygon p{static_cast<int>(next.polygons.size()) + 7000, {}};
    for (int j = 0; j < 4; ++j)
      p.vertices.push_back(c + size * Point2(std::cos(a + M_PI_2 * j), std::sin(a + M_PI_2 * j)));
    next.polygons.push_back(p);
  }
  const ObstacleField field(next.polygons, next.radius);
  if (!field.pointFree(next.start, next.radius) || !field.pointFree(next.goal, next.radius)) return false;
  req = next;
  return true;
}

TEST(TangentIncremental, RoomsReplansAfterSmallChangesNearThePathEqualFreshPlans) {
  const auto reference = fresh();
  int compared = 0;
  double built_incremental = 0.0, built_fresh = 0.0;
  for (unsigned seed = 0; seed < 6; ++seed) {
    std::mt19937 rng(seed);
    RoomsWorldOptions o;
    o.rooms_x = 3;
    o.rooms_y = 2 + static_cast<int>(seed % 2);
    o.safety_radius = seed % 3 == 2 ? 0.5 : 0.0;
    PlanRequest req = roomsWorld(o, rng);
    req.time_budget = 30.0;
    const auto incremental = tangent();
    PlanResult got = incremental->plan(req);
    for (int frame = 0; frame < 25; ++frame) {
      if (!changeNearPath(req, got.path, rng)) continue;
      const std::string what = "seed " + std::to_string(seed) + " frame " + std::to_string(frame);
      got = incremental->plan(req);
      const PlanResult want = reference->plan(req);
      expectSameResult(got, want, what);
      expectChecked(req, got, what);
      ASSERT_EQ(got.stats.at("incremental"), 1.0) << what;
      built_incremental += got.stats.at("lists_built");
      built_fresh += want.stats.at("lists_built");
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_LT(built_incremental, 0.6 * built_fresh);  // small worlds: a change near the path touches much of them
  std::cout << compared << " small changes; lists built: replans " << built_incremental << ", fresh " << built_fresh
            << "\n";
}

TEST(TangentIncremental, RadiusChangesAndOutgrownMapsStartAfresh) {
  std::mt19937 rng(8);
  const auto incremental = tangent();
  const auto reference = fresh();
  PlanRequest req = spreadWorld(rng, 40, 12.0, 0.2, 0.0);
  for (double r : {0.2, 0.3, 0.3, 0.1}) {
    req.radius = r;
    expectSameResult(incremental->plan(req), reference->plan(req), "radius " + std::to_string(r));
  }
  req.safety_radius = 0.5;
  expectSameResult(incremental->plan(req), reference->plan(req), "safety radius");
  // Far more obstacles, far outside the grid the field was built for.
  for (int k = 0; k < 400; ++k) {
    Polygon p = randomPolygon(rng, 40.0, 5000 + k);
    for (auto& v : p.vertices) v += Point2(20.0, 0.0);
    req.polygons.push_back(p);
  }
  req.goal = Point2(55.0, 30.0);
  const PlanResult got = incremental->plan(req);
  expectSameResult(got, reference->plan(req), "outgrown");
  expectChecked(req, got, "outgrown");
}

TEST(TangentIncremental, AnUnchangedWorldReusesEveryList) {
  std::mt19937 rng(3);
  PlanRequest req = spreadWorld(rng, 400, 40.0, 0.2, 0.0);
  const auto planner = tangent();
  const PlanResult first = planner->plan(req);
  ASSERT_EQ(first.status, PlanStatus::kOk);
  EXPECT_GT(first.stats.at("lists_built"), 0.0);
  EXPECT_EQ(first.stats.at("incremental"), 0.0);
  std::reverse(req.polygons.begin(), req.polygons.end());  // the same world in another order
  const PlanResult second = planner->plan(req);
  ASSERT_EQ(second.status, PlanStatus::kOk);
  EXPECT_EQ(second.stats.at("incremental"), 1.0);
  EXPECT_EQ(second.stats.at("lists_built"), 0.0);
  // Only the start's tangents and those to the goal (which belong to one request) are tested again.
  EXPECT_LT(second.stats.at("segment_checks"), 0.5 * first.stats.at("segment_checks"));
  EXPECT_NEAR(second.length, first.length, 1e-9 * first.length);
  std::cout << "segment checks: first " << first.stats.at("segment_checks") << ", second "
            << second.stats.at("segment_checks") << "\n";
}

TEST(TangentIncremental, ConcurrentPlansAgree) {
  std::mt19937 rng(17);
  std::vector<PlanRequest> requests;
  for (int k = 0; k < 6; ++k) requests.push_back(spreadWorld(rng, 50, 14.0, 0.2, k % 2 ? 0.5 : 0.0));
  std::vector<PlanResult> want;
  for (const auto& r : requests) want.push_back(fresh()->plan(r));
  const auto shared = tangent();
  std::vector<std::vector<PlanResult>> got(2);
  auto work = [&](int t) {
    for (int round = 0; round < 3; ++round)
      for (const auto& r : requests) got[t].push_back(shared->plan(r));
  };
  std::thread a(work, 0), b(work, 1);
  a.join();
  b.join();
  for (int t = 0; t < 2; ++t)
    for (size_t k = 0; k < got[t].size(); ++k)
      expectSameResult(got[t][k], want[k % requests.size()],
                       "thread " + std::to_string(t) + " plan " + std::to_string(k));
}

TEST(TangentPruning, PrunedGraphFindsTheFullGraphsOptimum) {
  std::mt19937 rng(2718);
  const auto full = tangent({{"incremental", "false"}, {"visibility_pruning", "false"}});
  const auto pruned = fresh();
  int compared = 0;
  for (int w = 0; w < 90; ++w) {
    const double extent = std::uniform_real_distribution<double>(5.0, 22.0)(rng);
    const int polygons = std::uniform_int_distribution<int>(5, 110)(rng);
    const double r = w % 5 == 0 ? 0.0 : std::uniform_real_distribution<double>(0.02, 0.45)(rng);
    const double safety = w % 4 == 1 ? 2.0 * r + 0.1 : 0.0;
    PlanRequest req = spreadWorld(rng, polygons, extent, r, safety);
    if (w % 3 == 2) {  // ends inside the world, not only at its corners
      std::uniform_real_distribution<double> at(0.0, extent);
      req.start = Point2(at(rng), at(rng));
      req.goal = Point2(at(rng), at(rng));
    }
    const std::string what = "world " + std::to_string(w);
    const PlanResult got = pruned->plan(req);
    expectSameResult(got, full->plan(req), what);
    expectChecked(req, got, what);
    compared += got.status == PlanStatus::kOk;
  }
  EXPECT_GT(compared, 45);
}

TEST(TangentPruning, PrunedGraphPushesFarFewerTangents) {
  std::mt19937 rng(5);
  PlanRequest req = spreadWorld(rng, 150, 30.0, 0.2, 0.0);
  const PlanResult full = tangent({{"incremental", "false"}, {"visibility_pruning", "false"}})->plan(req);
  const PlanResult pruned = fresh()->plan(req);
  ASSERT_EQ(full.status, PlanStatus::kOk);
  expectSameResult(pruned, full, "pruned");
  EXPECT_LT(pruned.stats.at("entries_pushed"), 0.25 * full.stats.at("entries_pushed"));
  EXPECT_LT(pruned.stats.at("segment_checks"), 0.5 * full.stats.at("segment_checks"));
}

// ---------------------------------------------------------------------------------------------------------
// The obstacle field after update() answers every query as a field built from the same polygons.

void expectSameAnswers(const ObstacleField& updated, const ObstacleField& built, std::mt19937& rng, double extent,
                       double r, const std::string& what) {
  std::uniform_real_distribution<double> at(-2.0, extent + 2.0), len(-3.0, 3.0), unit(0.0, 1.0);
  for (int q = 0; q < 300; ++q) {
    const Point2 a(at(rng), at(rng));
    const Point2 b = unit(rng) < 0.2 ? Point2(at(rng), at(rng)) : a + Point2(len(rng), len(rng));
    ASSERT_EQ(updated.pointFree(a, r), built.pointFree(a, r)) << what << " point " << q;
    ASSERT_EQ(updated.insideAny(a), built.insideAny(a)) << what << " inside " << q;
    ASSERT_EQ(updated.segmentFree(a, b, r), built.segmentFree(a, b, r)) << what << " segment " << q;
    const ArcSpan arc{a, 0.1 + unit(rng), 2.0 * M_PI * unit(rng), 2.0 * M_PI * unit(rng), unit(rng) < 0.5};
    ASSERT_EQ(updated.arcFree(arc, r), built.arcFree(arc, r)) << what << " arc " << q;
    ASSERT_EQ(updated.clearance(PathPiece(Segment{a, b})), built.clearance(PathPiece(Segment{a, b})))
        << what << " clearance " << q;
  }
}

TEST(ObstacleFieldUpdate, AnswersAsAFieldBuiltFromTheSamePolygons) {
  std::mt19937 rng(99);
  for (int sequence = 0; sequence < 12; ++sequence) {
    const double extent = std::uniform_real_distribution<double>(5.0, 20.0)(rng);
    const double r = sequence % 4 == 0 ? 0.0 : 0.25;
    PlanRequest req = spreadWorld(rng, 40, extent, r, 0.0);
    ObstacleField field(req.polygons, r, {req.start, req.goal}, true);
    for (int frame = 0; frame < 8; ++frame) {
      changeFrame(req, rng, extent);
      const FieldChange change = field.update(req.polygons, {req.start, req.goal});
      const ObstacleField built(req.polygons, r, {req.start, req.goal});
      size_t live = 0;
      for (const auto& p : field.polygons()) live += p.live();
      size_t nonempty = 0;
      for (const auto& p : req.polygons) nonempty += !p.vertices.empty();
      EXPECT_EQ(live, nonempty);
      EXPECT_EQ(field.liveEdges(), built.liveEdges());
      for (int slot : change.added) EXPECT_TRUE(field.polygons()[slot].live());
      for (int slot : change.removed)
        EXPECT_TRUE(!field.polygons()[slot].live() ||
                    std::find(change.added.begin(), change.added.end(), slot) != change.added.end());
      expectSameAnswers(field, built, rng, extent, r,
                        "sequence " + std::to_string(sequence) + " frame " + std::to_string(frame));
    }
    EXPECT_TRUE(field.update(req.polygons, {req.start, req.goal}).empty());  // nothing changed
  }
}

}  // namespace
