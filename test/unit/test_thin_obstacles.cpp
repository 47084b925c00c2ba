// Thin obstacles through the real core: a 3 cm post and chair legs leave fewer stored points than DBSCAN's
// N_min, yet every planned path keeps robot_radius from their true footprints. Also the noise grouping and
// the polygons it adds on their own: lone points stay noise, big clusters' polygons do not change.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "depth_polygon_nav/clustering/dbscan.hpp"
#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/planning/distance.hpp"
#include "depth_polygon_nav/planning/path_checker.hpp"
#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"
#include "depth_polygon_nav/polygon/noise_groups.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"
#include "depth_polygon_nav/polygon/polygonizer.hpp"
#include "depth_polygon_nav/sim/ground_truth.hpp"
#include "depth_polygon_nav/sim/simulator.hpp"
#include "depth_polygon_nav/world/world_model.hpp"

using namespace depth_polygon_nav;
using namespace depth_polygon_nav::sim;

namespace {
constexpr double kRobotRadius = 0.25;  // config/planner.yaml
constexpr double kSafetyRadius = 0.5;  // config/planner.yaml
constexpr double kLegSize = 0.03;      // a chair leg, a post
constexpr double kDeg = M_PI / 180.0;

template <class T>
std::shared_ptr<T> make(const ParameterSource& params = NoParameters()) {
  auto s = std::make_shared<T>();
  s->initialize("test", params);
  return s;
}

/// The polygonizer as config/world_model.yaml sets it up (DBSCAN N_min 10, concave hull, 1.5 m tiles).
Polygonizer shippedPolygonizer(NoisePolygonParams noise = {}) {
  PolygonizerParams p;
  p.max_polygon_extent = 1.5;
  p.noise = noise;
  return Polygonizer(make<DbscanClustering>(), make<ConcaveHull>(), p);
}

Shape leg(const Point2& c) { return Shape::box(c, kLegSize, kLegSize, 0.0, 0.45); }

/// The scene's thin parts plus a wall behind them, seen in three Kinect frames (noise on) from the origin
/// looking along +x (head tilted down as in the simulator launch), through the projector into a FRA world model with
/// its default 1 cm grid.
Points2 worldAfterThreeFrames(const std::vector<Shape>& thin, double disparity_sigma) {
  Scene scene;
  for (size_t i = 0; i < thin.size(); ++i)
    scene.objects.push_back(SceneObject::single("leg" + std::to_string(i), {0, 0}, thin[i]));
  scene.objects.push_back(SceneObject::single("wall", {3.4, 0}, Shape::box({0, 0}, 0.1, 4.0, 0, 2)));
  SimulatorConfig cfg;
  cfg.kinect.disparity_sigma = disparity_sigma;
  Simulator sim(scene, cfg, Pose2{}, 0.0, 25 * kDeg);  // launch/simulator.launch's tilt
  const DepthProjector projector(cfg.camera);
  WorldModelParams wp;
  wp.mode = WorldUpdateMode::kFRA;  // as config/world_model.yaml
  wp.decay_time = 0.3;
  WorldModel world(wp);
  for (int frame = 0; frame < 3; ++frame) {
    sim.advanceTo(frame / 30.0);
    std::vector<uint16_t> mm;
    sim.renderDepth(mm);
    DepthView view;
    view.width = cfg.camera.width;
    view.height = cfg.camera.height;
    view.data = mm.data();
    view.step = static_cast<size_t>(cfg.camera.width) * sizeof(uint16_t);
    const ProjectionResult projected = projector.project(view, sim.worldToOptical());
    world.update(projected.points, projected.footprint, Point2(0, 0), frame / 30.0);
  }
  return world.points();
}

/// Kinect-like frames of a room as the world model gets them: the walls of an 8 m x 8 m room around the
/// origin (dense, a big cluster each) and, per thin shape, 243 returns on its face towards the origin (the
/// 729 points per three frames of the door edge on real data), 1.5 mm range noise. The 1 cm grid keeps a
/// handful of cells of each face: fewer than N_min.
Points2 worldOfSyntheticFrames(const std::vector<Shape>& thin) {
  std::mt19937 rng(7);
  std::normal_distribution<double> range_noise(0.0, 0.0015);
  std::uniform_real_distribution<double> across(-kLegSize / 2, kLegSize / 2);
  WorldModelParams wp;
  wp.decay_time = 0.3;
  WorldModel world(wp);
  for (int frame = 0; frame < 3; ++frame) {
    Points2 points;
    for (double t = -4.0; t <= 4.0; t += 0.005)
      for (const Point2& p : {Point2(4.0, t), Point2(-4.0, t), Point2(t, 4.0), Point2(t, -4.0)})
        points.push_back(p + Point2(range_noise(rng), range_noise(rng)));
    for (const Shape& s : thin) {
      const Point2 c = s.center;
      const Point2 towards = -c.normalized();
      const Point2 side(-towards.y(), towards.x());
      for (int k = 0; k < 243; ++k)
        points.push_back(c + towards * (kLegSize / 2 + range_noise(rng)) + side * across(rng));
    }
    world.update(points, ViewFootprint{}, Point2(0, 0), frame / 30.0);
  }
  return world.points();
}

/// Plans from the origin to each goal among `polygons` and checks every path against the true footprints.
void expectPathsClearOf(const Polygons& polygons, const std::vector<Shape>& thin, const std::vector<Point2>& goals) {
  Polygons truth;
  for (const Shape& s : thin) truth.push_back(Polygon{static_cast<int>(truth.size()), footprintOf(s)});
  const PathChecker checker(truth);
  TangentVisibilityPlanner planner;
  planner.initialize("planner", NoParameters());
  for (const Point2& goal : goals) {
    SCOPED_TRACE("goal " + std::to_string(goal.x()) + ", " + std::to_string(goal.y()));
    PlanRequest request;
    request.polygons = polygons;
    request.goal = goal;
    request.radius = kRobotRadius;
    request.safety_radius = kSafetyRadius;
    const PlanResult plan = planner.plan(request);
    ASSERT_EQ(plan.status, PlanStatus::kOk) << plan.message;
    const PathCheckReport report = checker.check(plan.path, request.start, goal, kRobotRadius);
    EXPECT_TRUE(report.valid) << report.problem << " (clearance " << report.clearance << " m)";
    EXPECT_GE(report.clearance, kRobotRadius);
  }
}

/// Goals beyond an obstacle at (x, 0), straight behind and to either side. Not just behind it: its far side is
/// never seen, so a path that wraps round its back is held to the seen face only.
std::vector<Point2> goalsBehind(double x) { return {{x + 0.8, 0.0}, {x + 0.8, 0.2}, {x + 0.8, -0.2}}; }
}  // namespace

TEST(NoiseGroups, ChainsPointsWithinTheRadiusAndDropsSmallGroups) {
  const Points2 points{{0, 0}, {5, 5}, {0.04, 0}, {0.08, 0.0}, {5.2, 5}, {-3, 1}, {-3.01, 1}};
  const auto groups = groupNearbyPoints(points, 0.05, 2);
  ASSERT_EQ(groups.size(), 2u);  // (0,0)-(0.04,0)-(0.08,0) chained; the two at x = -3; the rest alone
  EXPECT_EQ(groups[0].size(), 3u);
  EXPECT_EQ(groups[0][2], Point2(0.08, 0.0));
  EXPECT_EQ(groups[1].size(), 2u);
  EXPECT_EQ(groupNearbyPoints(points, 0.05, 1).size(), 4u);  // the two lone ones as well
  EXPECT_TRUE(groupNearbyPoints(points, 0.0, 1).empty());
  EXPECT_TRUE(groupNearbyPoints({}, 0.05, 1).empty());
}

TEST(NoiseGroups, PaddedCornersShareCorners) {
  const Points2 corners = paddedCorners({{0, 0}, {0.01, 0}}, 0.005);
  EXPECT_EQ(corners.size(), 6u);  // two squares side by side share an edge
  EXPECT_TRUE(paddedCorners({}, 0.005).empty());
}

TEST(NoisePolygons, SmallGroupsGetSmallPolygonsLonePointsNone) {
  Points2 points;
  for (int i = 0; i <= 200; ++i) points.emplace_back(2.0, -1.0 + i * 0.01);  // a wall: one big cluster
  const Points2 post{{1.0, 0.0}, {1.01, 0.0}, {1.0, 0.01}, {1.02, 0.01}};
  points.insert(points.end(), post.begin(), post.end());
  points.emplace_back(0.5, 0.8);  // a lone outlier
  const PolygonizerResult off = shippedPolygonizer({0.0, 2, 0.005}).run(points);
  const PolygonizerResult on = shippedPolygonizer().run(points);
  EXPECT_EQ(off.noise_polygons, 0u);
  ASSERT_EQ(on.noise_polygons, 1u);
  ASSERT_EQ(on.polygons.size(), off.polygons.size() + 1);
  for (size_t i = 0; i < off.polygons.size(); ++i) EXPECT_EQ(on.polygons[i].vertices, off.polygons[i].vertices);
  EXPECT_EQ(on.clustering.labels, off.clustering.labels);  // the labels still say noise
  const Polygon& small = on.polygons.back();
  EXPECT_EQ(small.id, static_cast<int>(on.polygons.size()) - 1);
  ASSERT_GE(small.vertices.size(), 3u);
  EXPECT_TRUE(isSimplePolygon(small.vertices));
  EXPECT_GT(signedArea2(small.vertices), 0.0);
  for (const Point2& p : post) EXPECT_TRUE(pointInPolygon(p, small.vertices)) << p.transpose();
  EXPECT_FALSE(pointInPolygon(Point2(0.5, 0.8), small.vertices));
  // Every noise point a polygon when asked (min_points 1): the outlier too.
  EXPECT_EQ(shippedPolygonizer({0.05, 1, 0.005}).run(points).noise_polygons, 2u);
}

TEST(NoisePolygons, ParametersAreReadAndValidated) {
  MapParameterSource source({{"noise_radius", "0.1"}, {"noise_min_points", "3"}, {"noise_padding", "0.01"}});
  const PolygonizerParams p = PolygonizerParams::from(source);
  EXPECT_DOUBLE_EQ(p.noise.radius, 0.1);
  EXPECT_EQ(p.noise.min_points, 3u);
  EXPECT_DOUBLE_EQ(p.noise.padding, 0.01);
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"noise_radius", "-0.1"}, {"noise_min_points", "0"}, {"noise_padding", "-1"}}) {
    MapParameterSource bad;
    bad.set(key, value);
    try {
      PolygonizerParams::from(bad);
      ADD_FAILURE() << key << " = " << value << " accepted";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(ThinObstacles, RenderedPostKeepsPathsAway) {
  // The simulator's Kinect (quantised, with and without disparity noise) spreads the post's face over enough
  // cells for a cluster of its own; this holds the whole chain, renderer to planner, to the true footprint.
  for (double sigma : {0.0, 0.5}) {
    for (double distance : {1.5, 2.0}) {
      SCOPED_TRACE("post at " + std::to_string(distance) + " m, disparity sigma " + std::to_string(sigma));
      const std::vector<Shape> post{leg({distance, 0.0})};
      const PolygonizerResult polygons = shippedPolygonizer().run(worldAfterThreeFrames(post, sigma));
      expectPathsClearOf(polygons.polygons, post, goalsBehind(distance));
    }
  }
}

TEST(ThinObstacles, SparselyStoredPostStillKeepsPathsAway) {
  // As on real data: the post leaves fewer cells than N_min, DBSCAN calls them noise, and only their noise
  // polygon keeps the path away (without it the path runs through the post).
  for (double distance : {1.0, 1.5, 2.0}) {
    SCOPED_TRACE("post at " + std::to_string(distance) + " m");
    const std::vector<Shape> post{leg({distance, 0.0})};
    const Points2 world = worldOfSyntheticFrames(post);
    size_t stored = 0;
    for (const Point2& p : world) stored += (p - Point2(distance, 0)).norm() < 0.05;
    EXPECT_LT(stored, 10u);  // what makes DBSCAN call the post noise
    const PolygonizerResult polygons = shippedPolygonizer().run(world);
    EXPECT_GE(polygons.noise_polygons, 1u);
    expectPathsClearOf(polygons.polygons, post, goalsBehind(distance));
  }
}

TEST(ThinObstacles, SparselyStoredChairLegsStillKeepPathsAway) {
  const std::vector<Shape> legs{leg({1.6, -0.2}), leg({1.6, 0.2}), leg({2.0, -0.2}), leg({2.0, 0.2})};
  const PolygonizerResult polygons = shippedPolygonizer().run(worldOfSyntheticFrames(legs));
  EXPECT_GE(polygons.noise_polygons, 4u);  // one per leg: none is a cluster
  expectPathsClearOf(polygons.polygons, legs, goalsBehind(2.0));
}

TEST(ThinObstacles, RenderedChairLegsKeepPathsAway) {
  // Four legs of a 40 cm chair (the seat left out: only the legs keep the path away), 35 cm between legs,
  // too narrow for the robot's 50 cm.
  const std::vector<Shape> legs{leg({1.6, -0.2}), leg({1.6, 0.2}), leg({2.0, -0.2}), leg({2.0, 0.2})};
  const Points2 world = worldAfterThreeFrames(legs, 0.0);
  const PolygonizerResult polygons = shippedPolygonizer().run(world);
  expectPathsClearOf(polygons.polygons, legs, goalsBehind(2.0));
}
