// PCL's Euclidean cluster extraction behind our strategy interface (kept in its own translation unit: the
// PCL templates are heavy).
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <cmath>
#include <string>

#include "depth_polygon_nav/clustering/euclidean_clustering.hpp"
#include "depth_polygon_nav/clustering/cluster_labels.hpp"

namespace depth_polygon_nav {

void EuclideanClustering::onInitialize(const ParameterSource& params) {
  tolerance_ = params.get("tolerance", tolerance_);
  min_cluster_size_ = params.get("min_cluster_size", min_cluster_size_);
  max_cluster_size_ = params.get("max_cluster_size", max_cluster_size_);
  if (!std::isfinite(tolerance_) || tolerance_ <= 0.0)
    throw ParameterError("parameter 'tolerance' must be > 0, got " + std::to_string(tolerance_));
  if (min_cluster_size_ < 1 || max_cluster_size_ < min_cluster_size_)
    throw ParameterError("parameters 'min_cluster_size' (" + std::to_string(min_cluster_size_) +
                         ") and 'max_cluster_size' (" + std::to_string(max_cluster_size_) +
                         ") must satisfy 1 <= min <= max");
}

ClusteringResult EuclideanClustering::cluster(const Points2& points) const {
  ClusteringResult result;
  result.eps = tolerance_;
  result.labels.assign(points.size(), -1);
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  std::vector<size_t> index;  // cloud point -> input index
  for (size_t i = 0; i < points.size(); ++i) {
    // PCL works in float: a finite point beyond float's range would be infinite there (and PCL asserts).
    const pcl::PointXYZ p(static_cast<float>(points[i].x()), static_cast<float>(points[i].y()), 0.f);
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    cloud->push_back(p);
    index.push_back(i);
  }
  if (cloud->empty()) return result;
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(cloud);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(tolerance_);
  ec.setMinClusterSize(min_cluster_size_);
  ec.setMaxClusterSize(max_cluster_size_);
  ec.setSearchMethod(tree);
  ec.setInputCloud(cloud);
  ec.extract(clusters);
  for (size_t c = 0; c < clusters.size(); ++c)
    for (int k : clusters[c].indices) result.labels[index[static_cast<size_t>(k)]] = static_cast<int>(c);
  // PCL sorts clusters by size; renumber by first appearance in the input like the other methods.
  result.clusters = compactLabels(result.labels);
  return result;
}

}  // namespace depth_polygon_nav
