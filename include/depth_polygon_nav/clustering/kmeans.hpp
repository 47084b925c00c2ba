// k-means (thesis fig. 3.6), one of the methods the thesis compared DBSCAN with (3.1.4).
#pragma once

#include <cstdint>
#include "depth_polygon_nav/clustering/clustering_strategy.hpp"

namespace depth_polygon_nav {

/// Plugin depth_polygon_nav/KMeansClustering: Lloyd's algorithm with k-means++ seeding. Every finite point gets a
/// cluster (no noise); non-finite points are -1. Empty clusters are dropped and labels renumbered 0..count-1.
/// Parameters: k (default 8), seed (default 1; same seed and input give the same labels),
///             max_iterations (default 100).
class KMeansClustering : public ClusteringStrategy {
 public:
  ClusteringResult cluster(const Points2& points) const override;

 protected:
  void onInitialize(const ParameterSource& params) override;

 private:
  int k_ = 8;
  uint32_t seed_ = 1;
  int max_iterations_ = 100;
};

}  // namespace depth_polygon_nav
