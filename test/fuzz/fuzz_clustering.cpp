// Fuzz target: every clustering strategy (DBSCAN, k-means, Euclidean, affinity propagation), constructed directly,
// with fuzzed parameters and point sets (duplicates, collinear runs, non-finite and extreme values).
// Promise checked: one label per point, labels in -1..clusters-1, non-finite points are noise.
#include <map>
#include <memory>
#include <string>

#include "depth_polygon_nav/clustering/affinity_propagation.hpp"
#include "depth_polygon_nav/clustering/dbscan.hpp"
#include "depth_polygon_nav/clustering/euclidean_clustering.hpp"
#include "depth_polygon_nav/clustering/kmeans.hpp"
#include "fuzz_input.hpp"

using namespace depth_polygon_nav;

namespace {
std::string num(double v) { return std::to_string(v); }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::FuzzInput in(data, size);
  std::unique_ptr<ClusteringStrategy> strategy;
  MapParameterSource params;
  int max_points = 200;
  switch (in.byte() % 4) {
    case 0:
      strategy = std::make_unique<DbscanClustering>();
      params.set("eps", num(in.flag() ? 0.0 : in.nasty(0, 1)));
      params.set("min_points", std::to_string(in.range(-1, 12)));
      params.set("min_eps", num(in.nasty(0, 0.1)));
      break;
    case 1:
      strategy = std::make_unique<KMeansClustering>();
      params.set("k", std::to_string(in.range(-1, 12)));
      params.set("seed", std::to_string(in.range(0, 1000)));
      params.set("max_iterations", std::to_string(in.range(-1, 50)));
      break;
    case 2:
      strategy = std::make_unique<EuclideanClustering>();
      params.set("tolerance", num(in.nasty(0, 1)));
      params.set("min_cluster_size", std::to_string(in.range(-1, 10)));
      params.set("max_cluster_size", std::to_string(in.range(-1, 300)));
      break;
    default:
      strategy = std::make_unique<AffinityPropagationClustering>();
      max_points = 48;  // O(N^2) per iteration
      params.set("max_points", std::to_string(in.range(-1, 60)));
      params.set("damping", num(in.nasty(0.4, 1.0)));
      params.set("max_iterations", std::to_string(in.range(-1, 60)));
      params.set("convergence_iterations", std::to_string(in.range(-1, 20)));
      if (in.flag()) params.set("preference", num(in.nasty(-10, 1)));
      break;
  }
  const Points2 points = fuzz::fuzzPoints(in, max_points);
  fuzz::allowRefusal([&] {
    strategy->initialize("fuzz", params);
    const ClusteringResult result = strategy->cluster(points);
    if (result.labels.size() != points.size()) fuzz::fuzzFail("one label per point");
    if (result.clusters < 0) fuzz::fuzzFail("negative cluster count");
    for (size_t i = 0; i < points.size(); ++i) {
      const int label = result.labels[i];
      if (label < -1 || label >= result.clusters) fuzz::fuzzFail("label out of range");
      if (!isFinite(points[i]) && label != -1) fuzz::fuzzFail("non-finite point in a cluster");
    }
  });
  return 0;
}
