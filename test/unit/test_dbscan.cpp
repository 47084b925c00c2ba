// DBSCAN against a brute-force O(n^2) implementation of the definitions in core/dbscan.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/clustering/dbscan.hpp"
#include "depth_polygon_nav/sim/synthetic_scene.hpp"
#include "../../bench/real_frames.hpp"

using namespace depth_polygon_nav;

namespace {

struct Reference {
  std::vector<bool> core;
  std::vector<int> component;  // connected component of the core graph, -1 for non-core
  std::vector<std::vector<size_t>> neighbours;
};

// The definitions, literally (distances compared squared, as any implementation does): N_eps(p) = {q : d(p, q) < eps};
// core iff |N_eps(p)| > N_min; core points connected through chains of core points closer than eps.
Reference bruteForce(const Points2& pts, double eps, int min_points) {
  const size_t n = pts.size();
  Reference ref;
  ref.core.assign(n, false);
  ref.component.assign(n, -1);
  ref.neighbours.resize(n);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j)
      if ((pts[i] - pts[j]).squaredNorm() < eps * eps) ref.neighbours[i].push_back(j);
    ref.core[i] = ref.neighbours[i].size() > static_cast<size_t>(min_points);
  }
  int next = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!ref.core[i] || ref.component[i] >= 0) continue;
    std::vector<size_t> stack{i};
    ref.component[i] = next;
    while (!stack.empty()) {
      const size_t p = stack.back();
      stack.pop_back();
      for (size_t q : ref.neighbours[p])
        if (ref.core[q] && ref.component[q] < 0) {
          ref.component[q] = next;
          stack.push_back(q);
        }
    }
    ++next;
  }
  return ref;
}

void expectMatchesDefinition(const Points2& pts, double eps, int min_points) {
  SCOPED_TRACE("n=" + std::to_string(pts.size()) + " eps=" + std::to_string(eps) +
               " min_points=" + std::to_string(min_points));
  const ClusteringResult got = dbscan(pts, eps, min_points);
  const Reference ref = bruteForce(pts, eps, min_points);
  ASSERT_EQ(got.labels.size(), pts.size());
  // Partition of the core points: a bijection between reference components and our labels.
  std::map<int, int> ref_to_ours, ours_to_ref;
  int core_count = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!ref.core[i]) continue;
    ++core_count;
    ASSERT_GE(got.labels[i], 0) << "core point " << i << " labelled noise";
    auto [a, fresh_a] = ref_to_ours.emplace(ref.component[i], got.labels[i]);
    auto [b, fresh_b] = ours_to_ref.emplace(got.labels[i], ref.component[i]);
    ASSERT_EQ(a->second, got.labels[i]) << "core point " << i << " split from its component";
    ASSERT_EQ(b->second, ref.component[i]) << "core point " << i << " merged into another component";
  }
  EXPECT_EQ(got.clusters, static_cast<int>(ref_to_ours.size()));
  // Non-core points: border points take the label of a core neighbour, the rest are noise.
  for (size_t i = 0; i < pts.size(); ++i) {
    if (ref.core[i]) continue;
    std::set<int> allowed;
    for (size_t q : ref.neighbours[i])
      if (ref.core[q]) allowed.insert(got.labels[q]);
    if (allowed.empty()) {
      EXPECT_EQ(got.labels[i], -1) << "point " << i << " has no core neighbour but is labelled";
    } else {
      EXPECT_TRUE(allowed.count(got.labels[i])) << "border point " << i << " got label " << got.labels[i];
    }
  }
  // Labels are 0..clusters-1, numbered by first core point in input order.
  int expected_next = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    if (!ref.core[i]) continue;
    if (got.labels[i] == expected_next) ++expected_next;
    ASSERT_LT(got.labels[i], expected_next) << "labels not in first-appearance order";
  }
  (void)core_count;
}

Points2 randomBlobs(std::mt19937& rng, size_t n, int blobs, double spread, double extent) {
  std::uniform_real_distribution<double> u(0.0, extent);
  std::normal_distribution<double> g(0.0, spread);
  Points2 centres;
  for (int b = 0; b < blobs; ++b) centres.emplace_back(u(rng), u(rng));
  Points2 pts;
  for (size_t i = 0; i < n; ++i) {
    if (i % 5 == 0)
      pts.emplace_back(u(rng), u(rng));  // background noise
    else
      pts.push_back(centres[i % centres.size()] + Point2(g(rng), g(rng)));
  }
  return pts;
}

}  // namespace

TEST(Dbscan, MatchesDefinitionOnRandomSets) {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 40; ++trial) {
    const size_t n = 50 + static_cast<size_t>(trial) * 20;
    const Points2 pts = randomBlobs(rng, n, 1 + trial % 6, 0.1 + 0.05 * (trial % 3), 3.0);
    const double eps = 0.05 + 0.02 * (trial % 7);
    const int min_points = trial % 12;
    expectMatchesDefinition(pts, eps, min_points);
  }
}

TEST(Dbscan, MatchesDefinitionWithEstimatedEps) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const Points2 pts = randomBlobs(rng, 400, 4, 0.2, 4.0);
    expectMatchesDefinition(pts, estimateDbscanEps(pts, 10), 10);
  }
}

TEST(Dbscan, StrictNeighbourhoodOnLatticeDistances) {
  // Points on a unit lattice with eps exactly 1: lattice neighbours are NOT within eps (d < eps is strict).
  Points2 pts;
  for (int x = 0; x < 10; ++x)
    for (int y = 0; y < 10; ++y) pts.emplace_back(x, y);
  expectMatchesDefinition(pts, 1.0, 1);
  EXPECT_EQ(dbscan(pts, 1.0, 1).clusters, 0);
  expectMatchesDefinition(pts, 1.0 + 1e-9, 3);
  EXPECT_EQ(dbscan(pts, 1.0 + 1e-9, 3).clusters, 1);
  expectMatchesDefinition(pts, std::sqrt(2.0), 4);
  expectMatchesDefinition(pts, 2.0, 6);
}

TEST(Dbscan, SparseGridWithFarOutliers) {
  // Far-apart groups make the dense grid too large, so the sorted-cell index is used.
  std::mt19937 rng(3);
  Points2 pts = randomBlobs(rng, 300, 3, 0.05, 1.0);
  for (int k = 0; k < 30; ++k) pts.emplace_back(1000.0 + 0.01 * k, -500.0);
  pts.emplace_back(-2000.0, 3000.0);
  expectMatchesDefinition(pts, 0.04, 4);
}

TEST(Dbscan, SyntheticRoomMatchesDefinition) {
  SyntheticSceneParams p;
  p.points_per_room = 3000;
  const Points2 pts = makeSyntheticScene(p).points;
  expectMatchesDefinition(pts, estimateDbscanEps(pts, 10), 10);
}

TEST(Dbscan, KinectLikeWallsMatchDefinition) {
  // What the world model holds after a sweep: walls a few centimetres thick and ragged (noise growing with the
  // square of range), dense 1 cm patches near the robot, points on cell borders, exact duplicates.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> unit(0.0, 1.0);
  Points2 pts;
  for (int k = 0; k < 2500; ++k) {
    const double s = 8.0 * u(rng);
    Point2 p = s < 5.0 ? Point2(s, 0.0) : Point2(5.0, s - 5.0);
    const double range = (p - Point2(2.0, 2.0)).norm();
    p.y() += 0.0015 * range * range * unit(rng);
    pts.push_back(p);
  }
  for (int x = 0; x < 30; ++x)
    for (int y = 0; y < 20; ++y) pts.emplace_back(1.0 + 0.01 * x, 1.0 + 0.01 * y);
  for (int k = 0; k < 200; ++k) pts.push_back(pts[static_cast<size_t>(rng() % pts.size())]);
  const double eps = estimateDbscanEps(pts, 10);
  expectMatchesDefinition(pts, eps, 10);
  expectMatchesDefinition(pts, 0.01 * std::sqrt(2.0), 3);  // lattice diagonals on the boundary of eps
  expectMatchesDefinition(pts, 0.02, 10);
}

TEST(Dbscan, RealKinectWorldMatchesDefinition) {
  // A real frame (test/data/real/tum_fr1_xyz) as the world model holds it: a desk top filled at 1 cm, its edges
  // and the things on it. A 1.2 m square of it; then the same with far points, so the sorted-cell index is used.
  const Points2 world = bench::realWorldPoints(bench::realBand(false), 1);
  Eigen::AlignedBox2d box;
  for (const auto& p : world) box.extend(p);
  const Point2 corner = box.center() - Point2(0.6, 0.6);
  Points2 pts;
  for (const auto& p : world)
    if (((p - corner).array() >= 0.0).all() && ((p - corner).array() < 1.2).all()) pts.push_back(p);
  ASSERT_GT(pts.size(), 3000u);
  const double eps = estimateDbscanEps(pts, 10);
  expectMatchesDefinition(pts, eps, 10);
  expectMatchesDefinition(pts, 0.015, 4);
  Points2 sparse(pts.begin(), pts.begin() + 3000);
  sparse.emplace_back(500.0, -400.0);
  sparse.emplace_back(-700.0, 900.0);
  expectMatchesDefinition(sparse, eps, 10);
}

TEST(Dbscan, EpsEstimateIsEquation316) {
  // Unit square corners plus points: lambda = 2 * 3 = 6, m = 4, N_min = 10 -> eps = sqrt(6 * 10 / (4 pi)).
  const Points2 pts{Point2(0, 0), Point2(2, 0), Point2(0, 3), Point2(1, 1)};
  EXPECT_NEAR(estimateDbscanEps(pts, 10), std::sqrt(60.0 / (4.0 * M_PI)), 1e-12);
  // Axis-parallel line: the one-dimensional form, L N_min Gamma(1.5) / (m sqrt(pi)) = L N_min / (2 m).
  const Points2 line{Point2(0, 1), Point2(4, 1), Point2(2, 1)};
  EXPECT_NEAR(estimateDbscanEps(line, 3), 4.0 * 3.0 / (2.0 * 3.0), 1e-12);
  EXPECT_EQ(estimateDbscanEps(Points2{Point2(1, 1)}, 10), 0.0);
  EXPECT_EQ(estimateDbscanEps(Points2{}, 10), 0.0);
}

TEST(Dbscan, DegenerateInputs) {
  EXPECT_TRUE(dbscan(Points2{}, 0.1, 4).labels.empty());
  EXPECT_EQ(dbscan(Points2{Point2(1, 2)}, 0.1, 0).labels, std::vector<int>{0});  // N_min 0: alone is core
  EXPECT_EQ(dbscan(Points2{Point2(1, 2)}, 0.1, 1).labels, std::vector<int>{-1});
  const Points2 dup(20, Point2(0.5, 0.5));
  const auto r = dbscan(dup, 0.01, 10);
  EXPECT_EQ(r.clusters, 1);
  for (int l : r.labels) EXPECT_EQ(l, 0);
  const Points2 nan_mixed{Point2(0, 0), Point2(NAN, 0), Point2(0.001, 0), Point2(0, INFINITY)};
  const auto m = dbscan(nan_mixed, 0.01, 1);
  EXPECT_EQ(m.labels, (std::vector<int>{0, -1, 0, -1}));
  EXPECT_THROW(dbscan(dup, 0.0, 4), InputError);
  EXPECT_THROW(dbscan(dup, NAN, 4), InputError);
  EXPECT_THROW(dbscan(Points2{Point2(0, 0), Point2(1e12, 1e12)}, 1e-6, 4), InputError);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
