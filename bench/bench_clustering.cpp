// Clustering speed: our grid DBSCAN against PCL's EuclideanClusterExtraction (kd-tree) on the same points,
// the outlines of furnished rooms with 1 cm noise (core/synthetic_scene.hpp).
//   Cluster24k           24,000 points, one 6 m x 5 m room, eps from eq. 3.16, N_min 10; PCL with
//                        tolerance = the same eps
//   Cluster24kLinkage    the same with N_min 0 (every point core), i.e. the single-linkage clustering PCL does
//   ClusterScaling/N     N = 10k..1M points: 10k points per room, k x k rooms, so density and eps stay fixed
//   ClusterKinect24k     the world points of the thesis sweep (kinect_world.hpp): ragged walls, 1 cm dense patches
// bench_polygonize.cpp times the whole pipeline (DBSCAN, hull, smoothing).
// scripts/benchmark_report.py prints the ratios; scripts/scaling_slope.py the log-log slope of ClusterScaling.
#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <cmath>
#include <map>

#include "depth_polygon_nav/clustering/dbscan.hpp"
#include "depth_polygon_nav/sim/synthetic_scene.hpp"
#include "kinect_world.hpp"

using namespace depth_polygon_nav;

namespace {

constexpr int kMinPoints = 10;

const Points2& roomPoints(size_t points_per_room, int rooms_per_side) {
  static std::map<std::pair<size_t, int>, Points2> cache;
  auto key = std::make_pair(points_per_room, rooms_per_side);
  auto it = cache.find(key);
  if (it == cache.end()) {
    SyntheticSceneParams p;
    p.points_per_room = points_per_room;
    p.rooms_x = p.rooms_y = rooms_per_side;
    it = cache.emplace(key, makeSyntheticScene(p).points).first;
  }
  return it->second;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr toCloud(const Points2& pts) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(pts.size());
  for (const auto& p : pts) cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.f));
  return cloud;
}

void runOurs(benchmark::State& state, const Points2& pts, int min_points) {
  const double eps = estimateDbscanEps(pts, kMinPoints);
  int clusters = 0;
  for (auto _ : state) {
    ClusteringResult r = dbscan(pts, eps, min_points);
    clusters = r.clusters;
    benchmark::DoNotOptimize(r.labels.data());
  }
  state.counters["clusters"] = clusters;
  state.counters["eps_mm"] = eps * 1000.0;
  state.counters["points"] = static_cast<double>(pts.size());
}

// Kd-tree build and extraction, as a PCL user runs it on a cloud already in PCL form.
void runPcl(benchmark::State& state, const Points2& pts) {
  const double eps = estimateDbscanEps(pts, kMinPoints);
  const auto cloud = toCloud(pts);
  size_t clusters = 0;
  for (auto _ : state) {
    auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    tree->setInputCloud(cloud);
    std::vector<pcl::PointIndices> out;
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(eps);
    ec.setMinClusterSize(1);
    ec.setMaxClusterSize(static_cast<int>(pts.size()));
    ec.setSearchMethod(tree);
    ec.setInputCloud(cloud);
    ec.extract(out);
    clusters = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["clusters"] = static_cast<double>(clusters);
  state.counters["points"] = static_cast<double>(pts.size());
}

void Cluster24k__ours(benchmark::State& s) { runOurs(s, roomPoints(24000, 1), kMinPoints); }
void Cluster24k__pcl_euclidean(benchmark::State& s) { runPcl(s, roomPoints(24000, 1)); }
void Cluster24kLinkage__ours(benchmark::State& s) { runOurs(s, roomPoints(24000, 1), 0); }
void Cluster24kLinkage__pcl_euclidean(benchmark::State& s) { runPcl(s, roomPoints(24000, 1)); }

const Points2& scalingPoints(const benchmark::State& s) {
  const auto k = static_cast<int>(std::lround(std::sqrt(static_cast<double>(s.range(0)) / 10000.0)));
  return roomPoints(10000, k);
}
void ClusterKinect24k__ours(benchmark::State& s) { runOurs(s, bench::kinectPoints(1), kMinPoints); }
void ClusterKinect24k__pcl_euclidean(benchmark::State& s) { runPcl(s, bench::kinectPoints(1)); }
void ClusterScaling__ours(benchmark::State& s) { runOurs(s, scalingPoints(s), kMinPoints); }
void ClusterScaling__pcl_euclidean(benchmark::State& s) { runPcl(s, scalingPoints(s)); }

}  // namespace

BENCHMARK(Cluster24k__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(Cluster24k__pcl_euclidean)->Unit(benchmark::kMillisecond);
BENCHMARK(Cluster24kLinkage__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(Cluster24kLinkage__pcl_euclidean)->Unit(benchmark::kMillisecond);
BENCHMARK(ClusterKinect24k__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(ClusterKinect24k__pcl_euclidean)->Unit(benchmark::kMillisecond);
BENCHMARK(ClusterScaling__ours)
    ->Arg(10000)
    ->Arg(40000)
    ->Arg(160000)
    ->Arg(360000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(ClusterScaling__pcl_euclidean)
    ->Arg(10000)
    ->Arg(40000)
    ->Arg(160000)
    ->Arg(360000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
