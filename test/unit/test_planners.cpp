// Planner plugins: one conformance fixture every plugin passes (loaded by name through pluginlib), property
// tests over random worlds held to the independent PathChecker, and optimality of the tangent planner.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <queue>
#include <random>
#include <string>

#include "depth_polygon_nav/planning/ompl_planner.hpp"
#include "depth_polygon_nav/planning/path_checker.hpp"
#include "depth_polygon_nav/planning/planner_settings.hpp"
#include "depth_polygon_nav/ros/planner_conversions.hpp"
#include "depth_polygon_nav/sim/random_world.hpp"
#include "depth_polygon_nav/sim/rooms_world.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"

using namespace depth_polygon_nav;

namespace {

const char* kTangent = "depth_polygon_nav/TangentVisibilityPlanner";
const char* kOmpl = "depth_polygon_nav/OmplPlanner";
const char* kGrid = "depth_polygon_nav/GridAStarPlanner";

// Owned by main(): a function-local static would be destroyed after class_loader's own statics at exit.
StrategyLoader<PlannerStrategy>* g_loader = nullptr;
StrategyLoader<PlannerStrategy>& loader() { return *g_loader; }

std::shared_ptr<PlannerStrategy> load(const std::string& type, std::map<std::string, std::string> params = {}) {
  return loader().create(type, "planner", MapParameterSource(std::move(params)));
}

Polygon box(double x0, double y0, double x1, double y1, int id = 0) {
  return Polygon{id, {Point2(x0, y0), Point2(x1, y0), Point2(x1, y1), Point2(x0, y1)}};
}

/// Asserts the checker accepts the path; returns its report.
PathCheckReport expectValid(const PlanRequest& req, const PlanResult& res, const std::string& what) {
  PathChecker checker(req.polygons);
  auto rep = checker.check(res.path, req.start, req.goal, req.radius);
  EXPECT_TRUE(rep.valid) << what << ": " << rep.problem;
  EXPECT_NEAR(res.length, res.path.length(), 1e-9) << what;
  return rep;
}

struct PlannerCase {
  std::string label, type;
  std::map<std::string, std::string> params;
  bool proves_no_path;  ///< complete planners answer no_path; sampling ones run out of time
  double budget;
};

class PlannerConformance : public ::testing::TestWithParam<PlannerCase> {
 protected:
  PlanResult run(PlanRequest req) {
    req.time_budget = GetParam().budget;
    auto planner = load(GetParam().type, GetParam().params);
    return planner->plan(req);
  }
  static PlanRequest around() {
    PlanRequest req;
    req.polygons = {box(1, -1, 2, 1)};
    req.start = Point2(0, 0);
    req.goal = Point2(3, 0);
    req.radius = 0.2;
    return req;
  }
};

TEST_P(PlannerConformance, FreeSpaceIsAStraightLine) {
  PlanRequest req = around();
  req.polygons.clear();
  auto res = run(req);
  ASSERT_EQ(res.status, PlanStatus::kOk) << res.message;
  expectValid(req, res, "free");
  EXPECT_NEAR(res.length, 3.0, 1e-6);
}

TEST_P(PlannerConformance, GoesAroundABox) {
  PlanRequest req = around();
  auto res = run(req);
  ASSERT_EQ(res.status, PlanStatus::kOk) << res.message;
  auto rep = expectValid(req, res, "box");
  EXPECT_GE(rep.clearance, 0.2 - 1e-7);
  EXPECT_GT(res.length, 3.0);
  // The optimum is about 4.6 m (over the top or the bottom edge); sampling planners may wander more.
  EXPECT_LT(res.length, GetParam().proves_no_path ? 5.5 : 10.0);
}

TEST_P(PlannerConformance, ClockwiseConcaveAndDegenerateObstacles) {
  PlanRequest req;
  // A clockwise U opening to the left, a point and a segment obstacle.
  Polygon u{0,
            {Point2(1, -1), Point2(1, -0.6), Point2(2, -0.6), Point2(2, 0.6), Point2(1, 0.6), Point2(1, 1),
             Point2(2.5, 1), Point2(2.5, -1)}};
  std::reverse(u.vertices.begin(), u.vertices.end());
  req.polygons = {u, Polygon{1, {Point2(3.5, 0.0)}}, Polygon{2, {Point2(4.5, -1.0), Point2(4.5, 1.0)}}};
  req.start = Point2(1.5, 0.0);  // inside the U's mouth
  req.goal = Point2(6.0, 0.0);
  req.radius = 0.15;
  auto res = run(req);
  ASSERT_EQ(res.status, PlanStatus::kOk) << res.message;
  expectValid(req, res, "concave");
}

TEST_P(PlannerConformance, StartInCollision) {
  PlanRequest req = around();
  req.start = Point2(0.9, 0.0);  // 0.1 from the box, radius 0.2
  EXPECT_EQ(run(req).status, PlanStatus::kStartInCollision);
  req.start = Point2(1.5, 0.0);  // inside
  EXPECT_EQ(run(req).status, PlanStatus::kStartInCollision);
}

TEST_P(PlannerConformance, GoalInCollision) {
  PlanRequest req = around();
  req.goal = Point2(1.5, 0.5);
  EXPECT_EQ(run(req).status, PlanStatus::kGoalInCollision);
}

TEST_P(PlannerConformance, InvalidInput) {
  PlanRequest req = around();
  req.goal = Point2(std::nan(""), 0.0);
  EXPECT_EQ(run(req).status, PlanStatus::kInvalidInput);
  req = around();
  req.polygons[0].vertices[1].x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(run(req).status, PlanStatus::kInvalidInput);
  req = around();
  req.radius = -1.0;
  EXPECT_EQ(run(req).status, PlanStatus::kInvalidInput);
  // Found by fuzz_planners: finite but huge numbers overflowed the obstacle grid's size (undefined behaviour).
  req = around();
  req.radius = std::numeric_limits<double>::max();
  EXPECT_EQ(run(req).status, PlanStatus::kInvalidInput);
  req = around();
  req.goal = Point2(1e300, 0.0);
  EXPECT_EQ(run(req).status, PlanStatus::kInvalidInput);
  req = around();
  req.polygons[0].vertices[0].y() = -1e300;
  EXPECT_EQ(run(req).status, PlanStatus::kInvalidInput);
  req = around();
  req.safety_radius = 1e300;
  EXPECT_EQ(run(req).status, PlanStatus::kInvalidInput);
}

TEST_P(PlannerConformance, EnclosedGoalHasNoPath) {
  PlanRequest req;
  // Four touching walls around the goal (segments, some clockwise boxes).
  req.polygons = {Polygon{0, {Point2(4, -1), Point2(6, -1)}}, box(6, -1, 6.1, 1, 1),
                  Polygon{2, {Point2(6, 1), Point2(4, 1)}}, Polygon{3, {Point2(4, 1), Point2(4, -1)}}};
  req.start = Point2(0, 0);
  req.goal = Point2(5, 0);
  req.radius = 0.1;
  const auto res = run(req);
  if (GetParam().proves_no_path) {
    EXPECT_EQ(res.status, PlanStatus::kNoPath);
  } else {
    EXPECT_EQ(res.status, PlanStatus::kTimeout);
  }
  EXPECT_TRUE(res.path.empty());
}

TEST_P(PlannerConformance, NarrowGapIsPassedOnlyWhenWideEnough) {
  PlanRequest req;
  req.polygons = {box(1, 0.25, 2, 5), box(1, -5, 2, -0.25, 1)};  // gap 0.5 wide around y = 0
  req.start = Point2(0, 0);
  req.goal = Point2(3, 0);
  req.radius = 0.2;
  auto res = run(req);
  ASSERT_EQ(res.status, PlanStatus::kOk) << res.message;
  expectValid(req, res, "gap");
  // Complete planners go straight through; a sampling planner may find the long way round first.
  if (GetParam().proves_no_path) {
    EXPECT_LT(res.length, 3.2);
  }
  req.radius = 0.3;  // now the gap is too narrow: the path must go around
  res = run(req);
  ASSERT_EQ(res.status, PlanStatus::kOk) << res.message;
  expectValid(req, res, "around");
  EXPECT_GT(res.length, 10.0);
}

TEST_P(PlannerConformance, StartEqualsGoal) {
  PlanRequest req = around();
  req.goal = req.start;
  auto res = run(req);
  ASSERT_EQ(res.status, PlanStatus::kOk);
  EXPECT_NEAR(res.length, 0.0, 1e-9);
}

TEST_P(PlannerConformance, RoomsAndFurniturePathsPassTheChecker) {
  // Two furnished rooms joined by a door: walls, thin legs, seats and shelves, start and goal in either room.
  int found = 0;
  for (unsigned seed = 0; seed < 3; ++seed) {
    std::mt19937 rng(seed);
    RoomsWorldOptions o;
    o.rooms_x = 2;
    o.rooms_y = 1;
    const PlanRequest req = roomsWorld(o, rng);
    const auto res = run(req);
    const std::string what = "rooms " + std::to_string(seed);
    if (GetParam().proves_no_path) {
      ASSERT_EQ(res.status, PlanStatus::kOk) << what << ": " << res.message;
    }
    if (res.status != PlanStatus::kOk) continue;
    ++found;
    const auto rep = expectValid(req, res, what);
    EXPECT_GE(rep.clearance, req.radius - 1e-7) << what;
  }
  if (GetParam().proves_no_path) {
    EXPECT_EQ(found, 3);
  }
}

INSTANTIATE_TEST_SUITE_P(Plugins, PlannerConformance,
                         ::testing::Values(PlannerCase{"tangent", kTangent, {}, true, 1.0},
                                           PlannerCase{"grid", kGrid, {{"resolution", "0.02"}}, true, 5.0},
                                           PlannerCase{"rrtstar", kOmpl, {{"planner", "RRTstar"}}, false, 0.2},
                                           PlannerCase{"prmstar", kOmpl, {{"planner", "PRMstar"}}, false, 0.2},
                                           PlannerCase{"bitstar", kOmpl, {{"planner", "BITstar"}}, false, 0.2},
                                           PlannerCase{
                                               "informedrrtstar", kOmpl, {{"planner", "InformedRRTstar"}}, false, 0.2},
                                           PlannerCase{"rrtconnect", kOmpl, {{"planner", "RRTConnect"}}, false, 0.2}),
                         [](const auto& info) { return info.param.label; });

TEST_P(PlannerConformance, AdversarialInputsGiveStatusesNotCrashes) {
  std::vector<PlanRequest> cases;
  PlanRequest base = around();
  PlanRequest r = base;
  r.polygons.push_back(Polygon{7, {}});                                          // no vertices
  r.polygons.push_back(Polygon{8, {Point2(0, 2), Point2(0, 2), Point2(0, 2)}});  // one point, repeated
  cases.push_back(r);
  r = base;  // self-intersecting bow tie
  r.polygons = {Polygon{0, {Point2(1, -1), Point2(2, 1), Point2(2, -1), Point2(1, 1)}}};
  cases.push_back(r);
  r = base;  // many collinear vertices and a zero-area ring
  Polygon line{0, {}};
  for (int k = 0; k <= 20; ++k) line.vertices.emplace_back(1.5, -1.0 + 0.1 * k);
  r.polygons = {line, Polygon{1, {Point2(2.5, 1), Point2(2.5, 2), Point2(2.5, 1.5)}}};
  cases.push_back(r);
  r = base;  // start exactly at the robot radius from the box
  r.start = Point2(0.8, 0.0);
  cases.push_back(r);
  r = base;  // the robot covers everything
  r.radius = 10.0;
  cases.push_back(r);
  r = base;  // the farthest coordinates a request may hold
  r.start = Point2(-kMaxCoordinate, 0.0);
  r.goal = Point2(kMaxCoordinate, 3.0);
  cases.push_back(r);
  for (size_t k = 0; k < cases.size(); ++k) {
    const PlanResult res = run(cases[k]);
    if (res.status == PlanStatus::kOk) expectValid(cases[k], res, "adversarial case " + std::to_string(k));
    EXPECT_TRUE(res.status == PlanStatus::kOk || res.status == PlanStatus::kStartInCollision ||
                res.status == PlanStatus::kInvalidInput || res.status == PlanStatus::kTimeout)
        << k << ": " << toString(res.status) << " " << res.message;
  }
  EXPECT_EQ(run(cases[0]).status, PlanStatus::kOk);
  EXPECT_EQ(run(cases[3]).status, PlanStatus::kOk);
  EXPECT_EQ(run(cases[4]).status, PlanStatus::kStartInCollision);
}

TEST(PlannerLoading, UnknownNamesAreClearErrors) {
  EXPECT_THROW(load("depth_polygon_nav/NoSuchPlanner"), StrategyLoadError);
  EXPECT_THROW(load(kOmpl, {{"planner", "RRTsharp"}}), ParameterError);
  EXPECT_THROW(load(kGrid, {{"resolution", "0"}}), ParameterError);
}

// ---------------------------------------------------------------------------------------------------------
// Property tests over random worlds.

RandomWorldOptions worldOptions(std::mt19937& rng) {
  RandomWorldOptions o;
  o.polygons = std::uniform_int_distribution<int>(1, 25)(rng);
  o.extent = std::uniform_real_distribution<double>(3.0, 12.0)(rng);
  const double r = std::uniform_real_distribution<double>(-0.1, 0.4)(rng);
  o.radius = r < 0.0 ? 0.0 : r;
  o.safety_radius = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.3 ? o.radius * 3.0 : 0.0;
  return o;
}

TEST(TangentProperty, RandomWorldsNeverGiveACollidingPath) {
  auto planner = load(kTangent);
  std::mt19937 rng(12345);
  int ok = 0, blocked_ends = 0, none = 0;
  const int worlds = 3000;
  for (int w = 0; w < worlds; ++w) {
    PlanRequest req = randomWorld(worldOptions(rng), rng);
    const PlanResult res = planner->plan(req);
    switch (res.status) {
      case PlanStatus::kOk: {
        ++ok;
        PathChecker checker(req.polygons);
        auto rep = checker.check(res.path, req.start, req.goal, req.radius);
        ASSERT_TRUE(rep.valid) << "world " << w << ": " << rep.problem;
        EXPECT_NEAR(res.clearance, rep.clearance, 1e-6) << w;
        break;
      }
      case PlanStatus::kStartInCollision:
      case PlanStatus::kGoalInCollision:
        ++blocked_ends;
        break;
      case PlanStatus::kNoPath:
        ++none;
        break;
      default:
        FAIL() << "world " << w << ": unexpected status " << toString(res.status) << " " << res.message;
    }
  }
  EXPECT_GT(ok, worlds / 2);
  std::cout << "ok " << ok << ", blocked start/goal " << blocked_ends << ", no path " << none << "\n";
}

TEST(TangentProperty, NeverLongerThanAFineGridAndCompleteWhereTheGridIs) {
  auto tangent = load(kTangent);
  auto grid = load(kGrid, {{"resolution", "0.02"}});
  std::mt19937 rng(99);
  int compared = 0;
  for (int w = 0; w < 150; ++w) {
    RandomWorldOptions o = worldOptions(rng);
    o.safety_radius = 0.0;
    o.extent = 5.0;
    o.polygons = std::min(o.polygons, 12);
    PlanRequest req = randomWorld(o, rng);
    req.time_budget = 10.0;
    const PlanResult t = tangent->plan(req);
    const PlanResult g = grid->plan(req);
    if (g.status == PlanStatus::kOk) {
      // The grid is conservative: where it finds a path, one exists, and the optimum is not longer.
      ASSERT_EQ(t.status, PlanStatus::kOk) << "world " << w << ": grid found a path of " << g.length;
      expectValid(req, g, "grid world " + std::to_string(w));
      EXPECT_LE(t.length, g.length + 1e-6) << "world " << w;
      ++compared;
    }
    if (t.status == PlanStatus::kOk) expectValid(req, t, "tangent world " + std::to_string(w));
  }
  EXPECT_GT(compared, 50);
}

TEST(TangentProperty, NeverLongerThanOmpl) {
  auto tangent = load(kTangent);
  auto rrt = load(kOmpl, {{"planner", "RRTstar"}});
  std::mt19937 rng(4242);
  int compared = 0;
  for (int w = 0; w < 12; ++w) {
    RandomWorldOptions o = worldOptions(rng);
    o.safety_radius = 0.0;
    PlanRequest req = randomWorld(o, rng);
    req.time_budget = 0.3;
    const PlanResult t = tangent->plan(req);
    const PlanResult s = rrt->plan(req);
    if (s.status == PlanStatus::kOk) {
      expectValid(req, s, "ompl world " + std::to_string(w));
      ASSERT_EQ(t.status, PlanStatus::kOk) << w;
      EXPECT_LE(t.length, s.length + 1e-6) << "world " << w;
      ++compared;
    }
  }
  EXPECT_GT(compared, 4);
}

// r = 0: the classic visibility graph over every vertex (convex or not), built with the PathChecker alone.
double bruteForceShortest(const PlanRequest& req) {
  Points2 nodes{req.start, req.goal};
  for (const auto& p : req.polygons) nodes.insert(nodes.end(), p.vertices.begin(), p.vertices.end());
  PathChecker checker(req.polygons);
  const size_t n = nodes.size();
  std::vector<double> dist(n, std::numeric_limits<double>::infinity());
  std::vector<bool> done(n, false);
  dist[0] = 0.0;
  for (size_t it = 0; it < n; ++it) {
    size_t u = n;
    for (size_t k = 0; k < n; ++k)
      if (!done[k] && (u == n || dist[k] < dist[u])) u = k;
    if (u == n || !std::isfinite(dist[u])) break;
    done[u] = true;
    if (u == 1) break;
    for (size_t v = 0; v < n; ++v) {
      if (done[v]) continue;
      const double d = (nodes[v] - nodes[u]).norm();
      if (dist[u] + d >= dist[v]) continue;
      Path seg;
      seg.addSegment(nodes[u], nodes[v]);
      if (d == 0.0 || checker.check(seg, nodes[u], nodes[v], 0.0).valid) dist[v] = dist[u] + d;
    }
  }
  return dist[1];
}

TEST(TangentOptimality, ZeroRadiusMatchesBruteForceVisibilityGraph) {
  auto planner = load(kTangent);
  std::mt19937 rng(2024);
  int compared = 0;
  for (int w = 0; w < 400; ++w) {
    RandomWorldOptions o;
    o.polygons = std::uniform_int_distribution<int>(1, 6)(rng);
    o.extent = 4.0;
    o.max_vertices = 7;
    o.radius = 0.0;
    PlanRequest req = randomWorld(o, rng);
    const PlanResult res = planner->plan(req);
    if (res.status == PlanStatus::kStartInCollision || res.status == PlanStatus::kGoalInCollision) continue;
    const double best = bruteForceShortest(req);
    if (!std::isfinite(best)) {
      EXPECT_EQ(res.status, PlanStatus::kNoPath) << "world " << w;
      continue;
    }
    ASSERT_EQ(res.status, PlanStatus::kOk) << "world " << w << ": brute force found " << best;
    expectValid(req, res, "r=0 world " + std::to_string(w));
    EXPECT_NEAR(res.length, best, 1e-6) << "world " << w;
    ++compared;
  }
  EXPECT_GT(compared, 200);
}

// Tangent points of the line touching circle (c1, r1) and (c2, r2) on sides s1, s2 (see the planner).
bool discTangent(const Point2& c1, double r1, int s1, const Point2& c2, double r2, int s2, Point2& p1, Point2& p2) {
  const Point2 d = c2 - c1;
  const double dist = d.norm();
  if (dist < 1e-12) return false;
  const double sinb = -(s2 * r2 - s1 * r1) / dist;
  if (std::abs(sinb) > 1.0) return false;
  const double cosb = std::sqrt(1.0 - sinb * sinb);
  const Point2 w = d / dist, u(cosb * w.x() - sinb * w.y(), sinb * w.x() + cosb * w.y()), left(-u.y(), u.x());
  p1 = c1 - s1 * r1 * left;
  p2 = c2 - s2 * r2 * left;
  return true;
}

// r > 0: a plain graph over every tangent point of circles of radius r around every vertex (convex or not):
// all four common tangents of every pair, the tangents from start and goal, and the arcs between neighbouring
// tangent points on each circle, every edge kept only when the PathChecker accepts it. No cones, no turning
// directions, no lazy checks: its shortest path is the optimum the planner must reach.
class DiscGraph {
 public:
  explicit DiscGraph(const PlanRequest& req)
      : r_(req.radius), nodes_{req.start, req.goal}, adj_(2), checker_(req.polygons) {
    for (const auto& p : req.polygons) centers_.insert(centers_.end(), p.vertices.begin(), p.vertices.end());
    on_circle_.resize(centers_.size());
    tryEdge(0, 1);
    for (size_t i = 0; i < centers_.size(); ++i) addTangents(i);
    for (size_t i = 0; i < centers_.size(); ++i) addArcs(i);
  }

  /// Dijkstra from the start (node 0) to the goal (node 1); inf when the goal cannot be reached.
  double shortest() const {
    std::vector<double> dist(nodes_.size(), std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    dist[0] = 0.0;
    open.push({0.0, 0});
    while (!open.empty()) {
      const auto [d, u] = open.top();
      open.pop();
      if (d > dist[u]) continue;
      if (u == 1) return d;
      for (const auto& [v, w] : adj_[u])
        if (d + w < dist[v]) {
          dist[v] = d + w;
          open.push({dist[v], v});
        }
    }
    return std::numeric_limits<double>::infinity();
  }

 private:
  int addNode(const Point2& p, int circle) {
    nodes_.push_back(p);
    adj_.emplace_back();
    if (circle >= 0) on_circle_[circle].push_back(static_cast<int>(nodes_.size()) - 1);
    return static_cast<int>(nodes_.size()) - 1;
  }

  void tryEdge(int a, int b) {
    Path seg;
    seg.addSegment(nodes_[a], nodes_[b]);
    if (!checker_.check(seg, nodes_[a], nodes_[b], r_).valid) return;
    const double d = (nodes_[b] - nodes_[a]).norm();
    adj_[a].push_back({b, d});
    adj_[b].push_back({a, d});
  }

  /// The tangents from start and goal to circle i, and the common tangents of circle i and every later one.
  void addTangents(size_t i) {
    for (int end = 0; end < 2; ++end)
      for (int s = -1; s <= 1; s += 2) {
        Point2 p1, p2;
        if (!discTangent(nodes_[end], 0.0, 1, centers_[i], r_, s, p1, p2)) continue;
        const int b = addNode(p2, static_cast<int>(i));
        tryEdge(end, b);
      }
    for (size_t j = i + 1; j < centers_.size(); ++j)
      for (int s1 = -1; s1 <= 1; s1 += 2)
        for (int s2 = -1; s2 <= 1; s2 += 2) {
          Point2 p1, p2;
          if (!discTangent(centers_[i], r_, s1, centers_[j], r_, s2, p1, p2)) continue;
          const int a = addNode(p1, static_cast<int>(i)), b = addNode(p2, static_cast<int>(j));
          tryEdge(a, b);
        }
  }

  /// The arcs between neighbouring tangent points on circle i.
  void addArcs(size_t i) {
    auto& pts = on_circle_[i];
    auto angle = [&](int n) { return std::atan2(nodes_[n].y() - centers_[i].y(), nodes_[n].x() - centers_[i].x()); };
    std::sort(pts.begin(), pts.end(), [&](int a, int b) { return angle(a) < angle(b); });
    for (size_t k = 0; k < pts.size() && pts.size() > 1; ++k) {
      const int a = pts[k], b = pts[(k + 1) % pts.size()];
      Arc arc{centers_[i], r_, nodes_[a], nodes_[b], true};
      Path p;
      p.addArc(arc);
      if (!p.empty() && !checker_.check(p, nodes_[a], nodes_[b], r_).valid) continue;
      adj_[a].push_back({b, arc.length()});
      adj_[b].push_back({a, arc.length()});
    }
  }

  double r_;
  Points2 centers_, nodes_;
  std::vector<std::vector<std::pair<int, double>>> adj_;
  std::vector<std::vector<int>> on_circle_;
  PathChecker checker_;
};

double bruteForceDiscShortest(const PlanRequest& req) { return DiscGraph(req).shortest(); }

TEST(TangentOptimality, PositiveRadiusMatchesBruteForceTangentGraph) {
  auto planner = load(kTangent);
  std::mt19937 rng(77);
  int compared = 0;
  for (int w = 0; w < 120; ++w) {
    RandomWorldOptions o;
    o.polygons = std::uniform_int_distribution<int>(1, 5)(rng);
    o.extent = 4.0;
    o.max_vertices = 6;
    o.radius = std::uniform_real_distribution<double>(0.05, 0.3)(rng);
    PlanRequest req = randomWorld(o, rng);
    const PlanResult res = planner->plan(req);
    if (res.status == PlanStatus::kStartInCollision || res.status == PlanStatus::kGoalInCollision) continue;
    const double best = bruteForceDiscShortest(req);
    if (!std::isfinite(best)) {
      EXPECT_EQ(res.status, PlanStatus::kNoPath) << "world " << w;
      continue;
    }
    ASSERT_EQ(res.status, PlanStatus::kOk) << "world " << w << ": brute force found " << best;
    EXPECT_NEAR(res.length, best, 1e-6) << "world " << w;
    ++compared;
  }
  EXPECT_GT(compared, 60);
}

TEST(TangentOptimality, KnownLengthAroundASquare) {
  // Around the square [1,2]x[-1,1] from (0,0) to (3,0) with r = 0: via (1,1) and (2,1).
  PlanRequest req;
  req.polygons = {box(1, -1, 2, 1)};
  req.start = Point2(0, 0);
  req.goal = Point2(3, 0);
  const auto res = load(kTangent)->plan(req);
  ASSERT_EQ(res.status, PlanStatus::kOk);
  EXPECT_NEAR(res.length, 2.0 * std::sqrt(2.0) + 1.0, 1e-9);
}

TEST(TangentBudget, ATinyBudgetEndsInTimeout) {
  std::mt19937 rng(5);
  RandomWorldOptions o;
  o.polygons = 300;
  o.extent = 50.0;
  o.radius = 0.2;
  PlanRequest req = randomWorld(o, rng);
  req.start = Point2(-1, -1);
  req.goal = Point2(51, 51);
  auto planner = load(kTangent);
  req.time_budget = 1e-7;
  const auto fast = planner->plan(req);
  EXPECT_EQ(fast.status, PlanStatus::kTimeout) << toString(fast.status);
  EXPECT_TRUE(fast.path.empty());
  req.time_budget = 10.0;
  const auto full = planner->plan(req);
  ASSERT_EQ(full.status, PlanStatus::kOk);
  expectValid(req, full, "budget");
}

// ---------------------------------------------------------------------------------------------------------
// OMPL's budget with a far goal: the planners sample the whole bounding box of the problem.

/// The process's peak resident memory (kB) since the last resetPeak(), from /proc/self/status.
long peakRssKb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}
bool resetPeak() { return static_cast<bool>(std::ofstream("/proc/self/clear_refs") << "5"); }

TEST(OmplBudget, AFarGoalIsAnsweredWithinTheBudgetWithBoundedMemoryAndPublishablePoses) {
  // 10 km along a sparse world; the Planner nodelet's settings allow paths to 20 km at 0.2 m spacing.
  PlannerSettings settings;
  settings.time_budget = 0.5;
  settings.path_spacing = 0.2;
  settings.max_path_length = 2e4;
  ASSERT_NO_THROW(settings.validate());
  PlanRequest req;
  settings.applyTo(req);
  req.radius = 0.25;
  req.polygons = {box(3, -1, 4, 1), box(2500, 0.5, 2501, 3), box(7000, -3, 7002, -0.5)};
  req.start = Point2(0, 0);
  req.goal = Point2(1e4, 0);
  for (const std::string& name : OmplPlanner::plannerNames()) {
    auto planner = load(kOmpl, {{"planner", name}});
    ASSERT_TRUE(resetPeak());
    const long rss_before = peakRssKb();
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult res = planner->plan(req);
    std_msgs::Header header;
    const nav_msgs::Path poses = ros_conv::toNavPath(res.path, header, settings.path_spacing);  // what is published
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long grown_kb = peakRssKb() - rss_before;
    // solve() stops at the budget, simplification gets a tenth of it; the rest (obstacle field, clearance, the
    // poses) takes milliseconds.
    EXPECT_LT(seconds, 1.1 * settings.time_budget + 0.25) << name;
    EXPECT_LT(grown_kb, 256 * 1024) << name << ": peak memory grew by " << grown_kb / 1024 << " MB";
    ASSERT_TRUE(res.status == PlanStatus::kOk || res.status == PlanStatus::kTimeout)
        << name << ": " << toString(res.status) << " " << res.message;
    if (res.status != PlanStatus::kOk) {
      EXPECT_TRUE(poses.poses.empty()) << name;
      continue;
    }
    expectValid(req, res, name);
    EXPECT_LE(res.length, settings.max_path_length) << name;
    ASSERT_GE(poses.poses.size(), 2u) << name;
    EXPECT_LE(poses.poses.size(), kMaxPathSamples + res.path.pieces.size() + 1) << name;
    EXPECT_NEAR(poses.poses.back().pose.position.x, req.goal.x(), 1e-6) << name;
  }
}

// The same far goal straight through empty space: a path exactly max_path_length long still gives its poses
// (one more than max_path_length / path_spacing, plus one per piece for rounding up).
TEST(OmplBudget, ThePathAtTheLongestLengthIsPublishable) {
  PlannerSettings settings;
  settings.path_spacing = 0.1;
  settings.max_path_length = 1e4;
  PlanRequest req;
  settings.applyTo(req);
  req.start = Point2(0, 0);
  req.goal = Point2(1e4, 0);
  const PlanResult res = load(kTangent)->plan(req);
  ASSERT_EQ(res.status, PlanStatus::kOk) << res.message;
  EXPECT_DOUBLE_EQ(res.length, 1e4);
  std_msgs::Header header;
  nav_msgs::Path poses;
  ASSERT_NO_THROW(poses = ros_conv::toNavPath(res.path, header, settings.path_spacing));
  EXPECT_EQ(poses.poses.size(), kMaxPathSamples + 1);
}

// ---------------------------------------------------------------------------------------------------------
// Safeguard (thesis 4.4.4).

TEST(TangentSafeguard, KeepsTheSafetyDistanceWhereThereIsRoom) {
  PlanRequest req;
  req.polygons = {box(1, -1, 2, 1)};
  req.start = Point2(-2, 0);
  req.goal = Point2(5, 0);
  req.radius = 0.2;
  auto planner = load(kTangent);
  const auto plain = planner->plan(req);
  req.safety_radius = 0.6;
  const auto safe = planner->plan(req);
  ASSERT_EQ(plain.status, PlanStatus::kOk);
  ASSERT_EQ(safe.status, PlanStatus::kOk);
  expectValid(req, safe, "safe");
  EXPECT_NEAR(plain.clearance, 0.2, 1e-9);
  EXPECT_NEAR(safe.clearance, 0.6, 1e-6);
  EXPECT_GT(safe.length, plain.length);
  bool arc_radius_seen = false;
  for (const auto& p : safe.path.pieces)
    if (const auto* a = std::get_if<Arc>(&p)) arc_radius_seen |= std::abs(a->radius - 0.6) < 1e-12;
  EXPECT_TRUE(arc_radius_seen);
}

TEST(TangentSafeguard, NarrowGapUsesTheLargestClearanceThatFits) {
  PlanRequest req;
  req.polygons = {box(1, 0.5, 2, 6), box(1, -6, 2, -0.5, 1)};  // gap 1.0 wide
  req.start = Point2(-1, 0);
  req.goal = Point2(4, 0);
  req.radius = 0.2;
  req.safety_radius = 1.6;  // 1.6 and 0.8 do not fit next to the other wall, 0.4 does
  const auto res = load(kTangent)->plan(req);
  ASSERT_EQ(res.status, PlanStatus::kOk);
  auto rep = expectValid(req, res, "gap");
  EXPECT_LT(res.length, 6.0);  // through the gap
  EXPECT_GE(rep.clearance, 0.2 - 1e-9);
  for (const auto& p : res.path.pieces) {
    if (const auto* a = std::get_if<Arc>(&p)) {
      EXPECT_NEAR(a->radius, 0.4, 1e-12);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  StrategyLoader<PlannerStrategy> loader("depth_polygon_nav::PlannerStrategy");
  g_loader = &loader;
  return RUN_ALL_TESTS();
}
