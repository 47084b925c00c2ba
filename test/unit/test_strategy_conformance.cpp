// Every clustering and hull plugin, loaded through pluginlib by name as users load them, must keep the
// promises of its interface on ordinary and degenerate input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"
#include "depth_polygon_nav/sim/synthetic_scene.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "depth_polygon_nav/clustering/clustering_strategy.hpp"
#include "depth_polygon_nav/hull/hull_strategy.hpp"

using namespace depth_polygon_nav;
using Settings = std::map<std::string, std::string>;

namespace {

const std::vector<std::string> kClustering{"depth_polygon_nav/DbscanClustering", "depth_polygon_nav/KMeansClustering",
                                           "depth_polygon_nav/EuclideanClustering",
                                           "depth_polygon_nav/AffinityPropagationClustering"};
const std::vector<std::string> kHulls{"depth_polygon_nav/ConvexHull", "depth_polygon_nav/ConcaveHull",
                                      "depth_polygon_nav/AlphaShape"};

struct NamedPoints {
  std::string name;
  Points2 points;
};

// Input sets of at most 400 points (affinity propagation's default limit).
std::vector<NamedPoints> inputs() {
  std::vector<NamedPoints> sets;
  sets.push_back({"empty", {}});
  sets.push_back({"one point", {Point2(1.0, -2.0)}});
  sets.push_back({"two points", {Point2(0, 0), Point2(0.03, 0.04)}});
  sets.push_back({"duplicates", Points2(40, Point2(0.25, 0.5))});
  Points2 line;
  for (int k = 0; k < 100; ++k) line.emplace_back(0.25 * k, 0.5 + 0.125 * k);  // exactly collinear
  sets.push_back({"collinear", line});
  Points2 with_dups = line;
  with_dups.insert(with_dups.end(), line.begin(), line.begin() + 30);
  sets.push_back({"collinear with duplicates", with_dups});
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.05);
  Points2 blobs;
  for (int k = 0; k < 300; ++k) blobs.push_back(Point2(k % 3 * 1.0, k % 2 * 0.8) + Point2(g(rng), g(rng)));
  sets.push_back({"blobs", blobs});
  SyntheticSceneParams p;
  p.points_per_room = 400;
  p.walls = false;
  sets.push_back({"furniture outlines", makeSyntheticScene(p).points});
  Points2 u_shape;  // a U: concave hulls and alpha shapes should follow the notch
  for (int k = 0; k <= 40; ++k) {
    u_shape.emplace_back(0.0, 0.025 * k);
    u_shape.emplace_back(1.0, 0.025 * k);
    u_shape.emplace_back(0.025 * k, 0.0);
  }
  sets.push_back({"U shape", u_shape});
  return sets;
}

class ClusteringConformance : public ::testing::TestWithParam<std::string> {
 protected:
  StrategyLoader<ClusteringStrategy> loader_{"depth_polygon_nav::ClusteringStrategy"};
};

TEST_P(ClusteringConformance, LabelsCoverInputAndRange) {
  auto method = loader_.create(GetParam(), "clustering", NoParameters());
  ASSERT_TRUE(method);
  EXPECT_EQ(method->name(), "clustering");
  for (const auto& in : inputs()) {
    SCOPED_TRACE(in.name);
    const ClusteringResult r = method->cluster(in.points);
    ASSERT_EQ(r.labels.size(), in.points.size());
    ASSERT_GE(r.clusters, 0);
    std::set<int> used;
    for (int l : r.labels) {
      EXPECT_GE(l, -1);
      EXPECT_LT(l, r.clusters);
      if (l >= 0) used.insert(l);
    }
    EXPECT_EQ(static_cast<int>(used.size()), r.clusters) << "a cluster id without points";
    // Equal points are in the same cluster (or both noise).
    for (size_t i = 1; i < in.points.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (in.points[i] == in.points[j]) {
          ASSERT_EQ(r.labels[i], r.labels[j]);
        }
    // Deterministic.
    EXPECT_EQ(method->cluster(in.points).labels, r.labels);
  }
}

TEST_P(ClusteringConformance, NonFinitePointsAreNoise) {
  auto method = loader_.create(GetParam(), "clustering", NoParameters());
  Points2 pts(30, Point2(1.0, 1.0));
  pts.emplace_back(NAN, 1.0);
  pts.emplace_back(2.0, INFINITY);
  const ClusteringResult r = method->cluster(pts);
  ASSERT_EQ(r.labels.size(), pts.size());
  EXPECT_EQ(r.labels[30], -1);
  EXPECT_EQ(r.labels[31], -1);
  EXPECT_GE(r.labels[0], 0);
}

// Found by fuzz_clustering: a finite point beyond float's range (1e300) is infinite in PCL's float cloud, and
// its kd-tree asserted. Every method either refuses the extent (InputError, as DBSCAN's estimated eps does) or
// keeps one label per point and clusters the ordinary points.
TEST_P(ClusteringConformance, PointsBeyondFloatRangeDoNotBreakTheOthers) {
  auto method = loader_.create(GetParam(), "clustering", NoParameters());
  Points2 pts(30, Point2(1.0, 1.0));
  pts.emplace_back(1e300, -1e300);
  ClusteringResult r;
  try {
    r = method->cluster(pts);
  } catch (const InputError& e) {
    SUCCEED() << "refused: " << e.what();
    return;
  }
  ASSERT_EQ(r.labels.size(), pts.size());
  EXPECT_GE(r.labels[0], 0);
  for (int label : r.labels) EXPECT_LT(label, r.clusters);
}

TEST_P(ClusteringConformance, SeparatesTwoDistantGroups) {
  MapParameterSource params(Settings{{"k", "2"}});
  auto method = loader_.create(GetParam(), "clustering", params);
  Points2 pts;
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 0.02);
  for (int k = 0; k < 100; ++k) pts.push_back(Point2(k % 2 * 5.0, 0.0) + Point2(g(rng), g(rng)));
  const ClusteringResult r = method->cluster(pts);
  // No cluster mixes the two groups (a method may still split a group).
  std::map<int, size_t> group_of_label;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (r.labels[i] < 0) continue;
    auto [it, fresh] = group_of_label.emplace(r.labels[i], i % 2);
    EXPECT_EQ(it->second, i % 2) << "cluster " << r.labels[i] << " spans both groups";
  }
  EXPECT_GE(r.clusters, 2);
}

TEST_P(ClusteringConformance, RejectsBadParameter) {
  MapParameterSource bad(Settings{{"eps", "-1"}, {"k", "0"}, {"tolerance", "-0.1"}, {"max_points", "0"}});
  EXPECT_THROW(loader_.create(GetParam(), "clustering", bad), ParameterError);
}

INSTANTIATE_TEST_SUITE_P(AllPlugins, ClusteringConformance, ::testing::ValuesIn(kClustering),
                         [](const auto& info) { return info.param.substr(info.param.find('/') + 1); });

class HullConformance : public ::testing::TestWithParam<std::string> {
 protected:
  StrategyLoader<HullStrategy> loader_{"depth_polygon_nav::HullStrategy"};
};

TEST_P(HullConformance, SimpleCounterClockwiseFromInputContainingPoints) {
  auto hull = loader_.create(GetParam(), "hull", NoParameters());
  ASSERT_TRUE(hull);
  for (const auto& in : inputs()) {
    SCOPED_TRACE(in.name);
    const Points2& v = hull->hull(in.points).vertices;
    std::set<std::pair<double, double>> distinct;
    for (const auto& p : in.points) distinct.insert({p.x(), p.y()});
    for (const auto& p : v)
      EXPECT_TRUE(distinct.count({p.x(), p.y()})) << "vertex (" << p.x() << ", " << p.y() << ") not an input point";
    if (distinct.size() < 3 || in.name.rfind("collinear", 0) == 0) {
      EXPECT_EQ(v.size(), std::min<size_t>(distinct.size(), 2)) << "degenerate input: 1 or 2 extreme points";
      continue;
    }
    ASSERT_GE(v.size(), 3u);
    EXPECT_TRUE(isSimplePolygon(v));
    EXPECT_GT(signedArea2(v), 0.0) << "not counter-clockwise";
    // ConvexHull, ConcaveHull and the automatic AlphaShape all promise every point inside or on the boundary.
    for (const auto& p : in.points) ASSERT_TRUE(containsPoint(v, p, 1e-9)) << p.transpose();
  }
}

TEST_P(HullConformance, NonFinitePointsIgnored) {
  auto hull = loader_.create(GetParam(), "hull", NoParameters());
  Points2 pts{Point2(0, 0), Point2(1, 0), Point2(1, 1), Point2(0, 1), Point2(NAN, 0.5), Point2(0.5, -INFINITY)};
  const Points2 v = hull->hull(pts).vertices;
  ASSERT_EQ(v.size(), 4u);
  for (const auto& p : v) EXPECT_TRUE(isFinite(p));
}

TEST_P(HullConformance, NotLargerThanConvexHull) {
  StrategyLoader<HullStrategy> loader("depth_polygon_nav::HullStrategy");
  auto convex = loader.create("ConvexHull", "convex", NoParameters());
  auto hull = loader_.create(GetParam(), "hull", NoParameters());
  for (const auto& in : inputs())
    EXPECT_LE(polygonArea(hull->hull(in.points).vertices), polygonArea(convex->hull(in.points).vertices) + 1e-12)
        << in.name;
}

INSTANTIATE_TEST_SUITE_P(AllPlugins, HullConformance, ::testing::ValuesIn(kHulls),
                         [](const auto& info) { return info.param.substr(info.param.find('/') + 1); });

TEST(PluginDeclarations, EveryDeclaredPluginIsInTheSuites) {
  StrategyLoader<ClusteringStrategy> clustering("depth_polygon_nav::ClusteringStrategy");
  StrategyLoader<HullStrategy> hulls("depth_polygon_nav::HullStrategy");
  auto sorted = [](std::vector<std::string> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(sorted(clustering.declared()), sorted(kClustering));
  EXPECT_EQ(sorted(hulls.declared()), sorted(kHulls));
}

TEST(PluginDeclarations, ShortNamesAndUnknownNames) {
  StrategyLoader<ClusteringStrategy> loader("depth_polygon_nav::ClusteringStrategy");
  EXPECT_TRUE(loader.create("DbscanClustering", "c", NoParameters()));
  EXPECT_THROW(loader.create("NoSuchMethod", "c", NoParameters()), StrategyLoadError);
}

TEST(AffinityPropagationLimit, RefusesLargeInputWithClearError) {
  StrategyLoader<ClusteringStrategy> loader("depth_polygon_nav::ClusteringStrategy");
  auto ap = loader.create("AffinityPropagationClustering", "ap", NoParameters());
  const Points2 pts(401, Point2(0, 0));
  try {
    ap->cluster(pts);
    FAIL() << "401 points accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_points"), std::string::npos) << e.what();
  }
  auto small = loader.create("AffinityPropagationClustering", "ap", MapParameterSource(Settings{{"max_points", "20"}}));
  EXPECT_NO_THROW(small->cluster(Points2(20, Point2(1, 1))));
  EXPECT_THROW(small->cluster(Points2(21, Point2(1, 1))), InputError);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
