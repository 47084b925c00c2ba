// Clustering strategy (thesis 3.1.4): groups the world model's 2D points into obstacles.
#pragma once

#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/common/strategy.hpp"

namespace depth_polygon_nav {

struct ClusteringResult {
  std::vector<int> labels;  ///< one per input point, in input order; -1 = noise; clusters are 0..count-1
  int clusters = 0;
  double eps = 0.0;  ///< neighbourhood radius actually used, for density-based methods (0 otherwise)
};

class ClusteringStrategy : public Strategy {
 public:
  /// Throws InputError (core/camera_model.hpp) for input the method refuses (e.g. too many points).
  virtual ClusteringResult cluster(const Points2& points) const = 0;

 protected:
  ClusteringStrategy() = default;
};

}  // namespace depth_polygon_nav
