// The environment-model pipeline of thesis 3.1.4-3.1.6 without ROS: points -> clusters -> one hull per
// cluster -> smoothed polygons, with the time each stage took. The dpn tool and the Polygonizer nodelet both
// run this class, so the offline numbers are the online ones.
#pragma once

#include <memory>

#include "depth_polygon_nav/core/geometry.hpp"
#include "depth_polygon_nav/core/smoothing.hpp"
#include "depth_polygon_nav/strategies/clustering_strategy.hpp"
#include "depth_polygon_nav/strategies/hull_strategy.hpp"

namespace depth_polygon_nav {

struct PolygonizerTiming {
  double cluster_ms = 0.0;
  double hull_ms = 0.0;
  double smooth_ms = 0.0;
};

struct PolygonizerResult {
  /// Labels for every input point in input order; non-finite input points are labelled -1 (noise).
  ClusteringResult clustering;
  /// One polygon per cluster that has at least min_cluster_size points; Polygon::id is the cluster label.
  /// Counter-clockwise; 1 or 2 vertices when the cluster's points are all equal or collinear.
  Polygons polygons;
  PolygonizerTiming time_ms;
};

class Polygonizer {
 public:
  /// min_cluster_size: clusters with fewer points get no polygon (their points stay labelled).
  Polygonizer(std::shared_ptr<const ClusteringStrategy> clustering, std::shared_ptr<const HullStrategy> hull,
              SmoothingParams smoothing = {}, size_t min_cluster_size = 3);

  /// Thread-compatible: run() is const and keeps no state between calls.
  PolygonizerResult run(const Points2& points) const;

  const SmoothingParams& smoothing() const { return smoothing_; }
  size_t minClusterSize() const { return min_cluster_size_; }

 private:
  std::shared_ptr<const ClusteringStrategy> clustering_;
  std::shared_ptr<const HullStrategy> hull_;
  SmoothingParams smoothing_;
  size_t min_cluster_size_;
};

}  // namespace depth_polygon_nav
