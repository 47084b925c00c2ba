// The ROS-free pipeline on the synthetic furnished room, and the concave hull's thesis behaviour (fig. 3.9:
// concave hulls give back free space that convex hulls block).
#include <gtest/gtest.h>

#include <map>
#include <string>

#include <cmath>
#include <memory>
#include <random>
#include <Eigen/Geometry>

#include "depth_polygon_nav/clustering/dbscan.hpp"
#include "depth_polygon_nav/hull/alpha_shape.hpp"
#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/hull/convex_hull.hpp"
#include "depth_polygon_nav/sim/polygon_iou.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"
#include "depth_polygon_nav/polygon/polygonizer.hpp"
#include "depth_polygon_nav/sim/synthetic_scene.hpp"

using namespace depth_polygon_nav;
using Settings = std::map<std::string, std::string>;

namespace {
template <class T>
std::shared_ptr<T> make(const ParameterSource& params = NoParameters()) {
  auto s = std::make_shared<T>();
  s->initialize("test", params);
  return s;
}

SyntheticScene furnitureOnly() {
  SyntheticSceneParams p;
  p.points_per_room = 6000;
  p.walls = false;
  p.noise_sigma = 0.005;
  return makeSyntheticScene(p);
}
}  // namespace

TEST(Polygonizer, FurnishedRoomGivesSimplePolygonsPerObstacle) {
  SyntheticSceneParams params;
  params.points_per_room = 24000;
  const SyntheticScene scene = makeSyntheticScene(params);
  Polygonizer polygonizer(make<DbscanClustering>(), make<ConcaveHull>());
  const PolygonizerResult r = polygonizer.run(scene.points);
  ASSERT_EQ(r.clustering.labels.size(), scene.points.size());
  EXPECT_GT(r.clustering.eps, 0.0);
  // 6 furniture pieces plus the walls (the door gap splits nothing: the walls are one chain).
  EXPECT_GE(r.clustering.clusters, 7);
  EXPECT_LE(r.clustering.clusters, 12);
  for (const auto& poly : r.polygons) {
    SCOPED_TRACE(poly.id);
    ASSERT_GE(poly.vertices.size(), 3u);
    EXPECT_TRUE(isSimplePolygon(poly.vertices));
    EXPECT_GT(signedArea2(poly.vertices), 0.0);
  }
  EXPECT_GE(r.time_ms.cluster_ms, 0.0);
  EXPECT_GE(r.time_ms.hull_ms, 0.0);
  EXPECT_GE(r.time_ms.smooth_ms, 0.0);
}

TEST(Polygonizer, NonFiniteAndSmallClusters) {
  Points2 pts(20, Point2(0, 0));
  for (int k = 0; k < 20; ++k) pts.emplace_back(0.01 * k, 0.0);
  for (int k = 0; k < 20; ++k) pts.emplace_back(0.0, 0.01 * k);
  pts.emplace_back(NAN, 0.0);
  pts.emplace_back(5.0, 5.0);  // alone: noise
  Polygonizer polygonizer(make<DbscanClustering>(MapParameterSource(Settings{{"eps", "0.05"}, {"min_points", "2"}})),
                          make<ConvexHull>(), SmoothingParams{}, 3);
  const PolygonizerResult r = polygonizer.run(pts);
  ASSERT_EQ(r.clustering.labels.size(), pts.size());
  EXPECT_EQ(r.clustering.labels[60], -1);
  EXPECT_EQ(r.clustering.labels[61], -1);
  ASSERT_EQ(r.polygons.size(), 1u);
  EXPECT_EQ(r.polygons[0].id, 0);
  EXPECT_EQ(r.polygons[0].vertices.size(), 3u);

  Polygonizer picky(make<DbscanClustering>(MapParameterSource(Settings{{"eps", "0.05"}, {"min_points", "2"}})),
                    make<ConvexHull>(), SmoothingParams{}, 100);
  EXPECT_TRUE(picky.run(pts).polygons.empty());
  EXPECT_TRUE(picky.run(Points2{}).polygons.empty());
}

TEST(PolygonizerParams, FromOneSourceAndRefusedByName) {
  const PolygonizerParams p = PolygonizerParams::from(MapParameterSource(
      Settings{{"min_cluster_size", "7"}, {"max_polygon_extent", "1.5"}, {"douglas_peucker_tolerance", "0.02"}}));
  EXPECT_EQ(p.min_cluster_size, 7u);
  EXPECT_DOUBLE_EQ(p.max_polygon_extent, 1.5);
  EXPECT_DOUBLE_EQ(p.smoothing.douglas_peucker_tolerance, 0.02);
  EXPECT_DOUBLE_EQ(p.smoothing.min_vertex_distance, SmoothingParams().min_vertex_distance);
  const Polygonizer polygonizer(make<DbscanClustering>(), make<ConcaveHull>(), p);
  EXPECT_EQ(polygonizer.minClusterSize(), 7u);
  EXPECT_DOUBLE_EQ(polygonizer.maxExtent(), 1.5);

  auto refusedNaming = [](const Settings& s, const std::string& name) {
    try {
      PolygonizerParams::from(MapParameterSource(s));
    } catch (const ParameterError& e) {
      return std::string(e.what()).find(name) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refusedNaming({{"min_cluster_size", "0"}}, "min_cluster_size"));
  EXPECT_TRUE(refusedNaming({{"max_polygon_extent", "-1"}}, "max_polygon_extent"));
  EXPECT_TRUE(refusedNaming({{"collinear_tolerance", "-0.1"}}, "collinear_tolerance"));
}

TEST(Polygonizer, RejectsMissingStrategy) { EXPECT_THROW(Polygonizer(nullptr, make<ConvexHull>()), ParameterError); }

TEST(ConcaveHull, FollowsTheLShapedDeskAndBeatsConvexOnIoU) {
  const SyntheticScene scene = furnitureOnly();
  Polygonizer convex(make<DbscanClustering>(), make<ConvexHull>());
  Polygonizer concave(make<DbscanClustering>(), make<ConcaveHull>(MapParameterSource(Settings{{"max_edge", "0.1"}})));
  const auto rc = convex.run(scene.points), rk = concave.run(scene.points);
  ASSERT_EQ(rc.polygons.size(), scene.furniture.size());
  const AreaScore sc = scoreAreas(rc.polygons, scene.furniture), sk = scoreAreas(rk.polygons, scene.furniture);
  // Furniture outlines are closed, so both hulls cover the pieces; the convex hull of the L also blocks the
  // corner of free space it spans.
  EXPECT_GT(sc.iou, 0.8);
  EXPECT_GT(sk.iou, sc.iou + 0.01);
  EXPECT_GT(sk.iou, 0.9);
}

TEST(ConcaveHull, LongMaxEdgeIsTheConvexHull) {
  // A noisy U 1 m wide and 0.5 m deep: the notch is within reach of hullfit's distance rule (a candidate
  // must be closer to the edge's start than the edge is long). Noise keeps most points off the convex hull,
  // where hullfit can use them.
  Points2 u;
  auto jitter = [](int k) { return 0.004 * std::sin(12.9898 * k); };
  for (int k = 0; k <= 40; ++k) {
    u.emplace_back(jitter(k), 0.0125 * k);
    u.emplace_back(1.0 + jitter(k + 100), 0.0125 * k);
    u.emplace_back(0.025 * k, jitter(k + 200));
  }
  EXPECT_EQ(concaveHull(u, 10.0), convexHullWithBoundaryPoints(u));
  const Points2 notched = concaveHull(u, 0.05);
  EXPECT_TRUE(isSimplePolygon(notched));
  EXPECT_GT(signedArea2(notched), 0.0);
  EXPECT_LT(polygonArea(notched), 0.25 * polygonArea(convexHull(u)));  // the U's inside is given back
  for (const auto& p : u) EXPECT_TRUE(containsPoint(notched, p, 1e-9));
}

TEST(AlphaShape, ExplicitRadiusFollowsTheU) {
  Points2 u;
  for (int k = 0; k <= 40; ++k) {
    u.emplace_back(0.0, 0.025 * k);
    u.emplace_back(1.0, 0.025 * k);
    u.emplace_back(0.025 * k, 0.0);
  }
  const Points2 a = alphaShapeHull(u, 0.05);
  ASSERT_GE(a.size(), 3u);
  EXPECT_TRUE(isSimplePolygon(a));
  EXPECT_GT(signedArea2(a), 0.0);
  EXPECT_LT(polygonArea(a), 0.2 * polygonArea(convexHull(u)));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

TEST(Polygonizer, TilingKeepsTheRoomInsideTheWallsFree) {
  // Walls of a 6 x 5 m room with a door gap: one cluster. Its single hull covers the room, robot and all;
  // hulled per 1 m tile, the pieces follow the walls and leave the middle free, and still cover the walls.
  SyntheticSceneParams params;
  params.points_per_room = 12000;
  params.noise_sigma = 0.005;
  const SyntheticScene scene = makeSyntheticScene(params);
  Eigen::AlignedBox2d box;
  for (const auto& p : scene.points) box.extend(p);
  const Point2 centre = box.center();
  auto coveringCentre = [&](const Polygons& polys) {
    size_t n = 0;
    for (const auto& poly : polys) n += (poly.vertices.size() >= 3 && containsPoint(poly.vertices, centre)) ? 1 : 0;
    return n;
  };
  const Polygonizer whole(make<DbscanClustering>(), make<ConvexHull>());
  EXPECT_GE(coveringCentre(whole.run(scene.points).polygons), 1u);

  const Polygonizer tiled(make<DbscanClustering>(), make<ConvexHull>(), SmoothingParams(), 3, 1.0);
  const PolygonizerResult r = tiled.run(scene.points);
  EXPECT_EQ(coveringCentre(r.polygons), 0u);
  for (size_t i = 0; i < r.polygons.size(); ++i) EXPECT_EQ(r.polygons[i].id, static_cast<int>(i));
  // Every clustered point lies in (or on) one of the tile hulls, give or take what smoothing shaves off
  // (vertices within min_vertex_distance or collinear_tolerance of their neighbours).
  size_t outside = 0;
  for (size_t i = 0; i < scene.points.size(); ++i) {
    if (r.clustering.labels[i] < 0) continue;
    bool inside = false;
    for (const auto& poly : r.polygons) {
      constexpr double kShaved = 0.011;
      inside = poly.vertices.size() >= 3
                   ? containsPoint(poly.vertices, scene.points[i], kShaved)
                   : pointSegmentDistance(scene.points[i], poly.vertices.front(), poly.vertices.back()) < kShaved;
      if (inside) break;
    }
    outside += inside ? 0 : 1;
  }
  EXPECT_EQ(outside, 0u);
  EXPECT_THROW(Polygonizer(make<DbscanClustering>(), make<ConvexHull>(), SmoothingParams(), 3, -1.0), ParameterError);
}

TEST(Polygonizer, TilesAreSquaresOfMaxExtentInColumnThenRowOrder) {
  // One cluster (eps larger than the spread) hulled per tile, against grouping by the tile's (column, row).
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Points2 pts;
  for (int k = 0; k < 400; ++k) pts.emplace_back(3.0 * u(rng), 2.0 * u(rng));
  SmoothingParams none;
  none.min_vertex_distance = none.collinear_tolerance = 0.0;
  // 0.7 m: a few tiles, one bucket each; 0.01 m: more tiles than points, grouped by sorting.
  for (double extent : {0.7, 0.01}) {
    SCOPED_TRACE(extent);
    const Polygonizer tiled(make<DbscanClustering>(MapParameterSource(Settings{{"eps", "10"}, {"min_points", "0"}})),
                            make<ConvexHull>(), none, 3, extent);
    const PolygonizerResult r = tiled.run(pts);
    Eigen::AlignedBox2d box;
    for (const auto& p : pts) box.extend(p);
    std::map<std::pair<long, long>, Points2> by_tile;
    for (const auto& p : pts) {
      const Point2 rel = (p - box.min()) / extent;
      by_tile[{static_cast<long>(std::floor(rel.x())), static_cast<long>(std::floor(rel.y()))}].push_back(p);
    }
    ASSERT_EQ(r.polygons.size(), by_tile.size());
    size_t i = 0;
    for (const auto& [key, tile] : by_tile) EXPECT_EQ(r.polygons[i++].vertices, convexHull(tile));
  }
}

namespace {
// DBSCAN that counts how often it clusters.
class CountingDbscan : public DbscanClustering {
 public:
  ClusteringResult cluster(const Points2& points) const override {
    ++calls;
    return DbscanClustering::cluster(points);
  }
  mutable int calls = 0;
};

void expectSamePolygons(const Polygons& a, const Polygons& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].vertices, b[i].vertices);
  }
}
}  // namespace

TEST(PolygonizerMemo, UnchangedWorldGivesTheSamePolygonsWithoutClustering) {
  auto clustering = make<CountingDbscan>();
  const auto polygonizer = std::make_shared<const Polygonizer>(clustering, make<ConcaveHull>());
  const Points2 points = furnitureOnly().points;
  const PolygonizerResult fresh = polygonizer->run(points);
  ASSERT_GT(fresh.polygons.size(), 2u);
  ASSERT_EQ(clustering->calls, 1);

  PolygonizerMemo memo;
  expectSamePolygons(memo.run(polygonizer, points).polygons, fresh.polygons);
  EXPECT_FALSE(memo.reused());
  EXPECT_EQ(clustering->calls, 2);
  const Points2 copy = points;  // the same content in another message
  const PolygonizerResult& again = memo.run(polygonizer, copy);
  EXPECT_TRUE(memo.reused());
  EXPECT_EQ(clustering->calls, 2);
  expectSamePolygons(again.polygons, fresh.polygons);
  EXPECT_EQ(again.clustering.labels, fresh.clustering.labels);
  EXPECT_EQ(memo.reuses(), 1u);
}

TEST(PolygonizerMemo, AChangedPointOrPolygonizerRunsAgain) {
  auto clustering = make<CountingDbscan>();
  const auto polygonizer = std::make_shared<const Polygonizer>(clustering, make<ConvexHull>());
  Points2 points = furnitureOnly().points;
  PolygonizerMemo memo;
  const Polygons before = memo.run(polygonizer, points).polygons;
  ASSERT_FALSE(before.empty());

  // One corner of the first polygon moved 5 cm outwards: same count, one point different.
  const Point2 corner = before[0].vertices[0];
  Point2 centre = Point2::Zero();
  for (const auto& v : before[0].vertices) centre += v / static_cast<double>(before[0].vertices.size());
  size_t k = 0;
  while (k < points.size() && points[k] != corner) ++k;
  ASSERT_LT(k, points.size());
  points[k] += 0.05 * (corner - centre).normalized();
  const PolygonizerResult& changed = memo.run(polygonizer, points);
  EXPECT_FALSE(memo.reused());
  EXPECT_EQ(clustering->calls, 2);
  expectSamePolygons(changed.polygons, polygonizer->run(points).polygons);
  EXPECT_NE(changed.polygons[0].vertices, before[0].vertices);

  // New settings are a new Polygonizer: the same points run again through it.
  const auto other = std::make_shared<const Polygonizer>(clustering, make<ConcaveHull>());
  memo.run(other, points);
  EXPECT_FALSE(memo.reused());
  EXPECT_EQ(clustering->calls, 4);
  EXPECT_EQ(memo.reuses(), 0u);
  EXPECT_THROW(memo.run(nullptr, points), std::invalid_argument);
}
