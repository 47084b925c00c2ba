// Clustering strategies exported to pluginlib (declared in clustering_plugins.xml).
#include <pluginlib/class_list_macros.hpp>

#include "depth_polygon_nav/clustering/dbscan.hpp"
#include "depth_polygon_nav/clustering/affinity_propagation.hpp"
#include "depth_polygon_nav/clustering/euclidean_clustering.hpp"
#include "depth_polygon_nav/clustering/kmeans.hpp"

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::DbscanClustering, depth_polygon_nav::ClusteringStrategy)
PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::KMeansClustering, depth_polygon_nav::ClusteringStrategy)
PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::EuclideanClustering, depth_polygon_nav::ClusteringStrategy)
PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::AffinityPropagationClustering, depth_polygon_nav::ClusteringStrategy)
