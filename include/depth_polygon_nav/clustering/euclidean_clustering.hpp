// PCL's Euclidean cluster extraction, the usual ROS choice, as a clustering strategy.
#pragma once

#include "depth_polygon_nav/clustering/clustering_strategy.hpp"

namespace depth_polygon_nav {

/// Plugin depth_polygon_nav/EuclideanClustering: pcl::EuclideanClusterExtraction (kd-tree) on the points
/// at z = 0. Clusters outside [min_cluster_size, max_cluster_size] are noise (-1), and so are points that are
/// not finite in float (PCL's precision).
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

}  // namespace depth_polygon_nav
