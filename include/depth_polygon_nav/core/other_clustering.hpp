// The clustering methods the thesis compared DBSCAN with (3.1.4): k-means (fig. 3.6), affinity propagation
// (small sets only), and PCL's Euclidean cluster extraction, the usual ROS choice.
#pragma once

#include <cstdint>
#include <optional>

#include "depth_polygon_nav/strategies/clustering_strategy.hpp"

namespace depth_polygon_nav {

/// Plugin depth_polygon_nav/KMeans: Lloyd's algorithm with k-means++ seeding. Every finite point gets a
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

/// Plugin depth_polygon_nav/EuclideanClustering: pcl::EuclideanClusterExtraction (kd-tree) on the points
/// at z = 0. Clusters outside [min_cluster_size, max_cluster_size] are noise (-1).
/// Parameters: tolerance [m] (default 0.05), min_cluster_size (default 1), max_cluster_size (default 10^9).
class EuclideanClustering : public ClusteringStrategy {
 public:
  ClusteringResult cluster(const Points2& points) const override;

 protected:
  void onInitialize(const ParameterSource& params) override;

 private:
  double tolerance_ = 0.05;
  int min_cluster_size_ = 1;
  int max_cluster_size_ = 1000000000;
};

/// Plugin depth_polygon_nav/AffinityPropagation (Frey & Dueck 2007): similarity -|p - q|^2, preference the
/// median similarity unless given. Memory and time are O(N^2) per iteration, so inputs above max_points
/// are refused with InputError. Parameters: max_points (default 400), damping (default 0.9, in [0.5, 1);
/// 0.5 oscillates on symmetric layouts of obstacle points),
/// max_iterations (default 200), convergence_iterations (default 15), preference (default: median).
class AffinityPropagationClustering : public ClusteringStrategy {
 public:
  ClusteringResult cluster(const Points2& points) const override;

 protected:
  void onInitialize(const ParameterSource& params) override;

 private:
  int max_points_ = 400;
  double damping_ = 0.9;
  int max_iterations_ = 200;
  int convergence_iterations_ = 15;
  std::optional<double> preference_;
};

/// Renumbers labels >= 0 to 0..count-1 in order of first appearance; returns count.
int compactLabels(std::vector<int>& labels);

/// Indices of the finite points, ascending (the methods label the others -1).
std::vector<size_t> finiteIndices(const Points2& points);

}  // namespace depth_polygon_nav
