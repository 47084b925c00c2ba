// Affinity propagation (thesis 3.1.4), for small point sets only.
#pragma once

#include <optional>
#include "depth_polygon_nav/clustering/clustering_strategy.hpp"

namespace depth_polygon_nav {

/// Plugin depth_polygon_nav/AffinityPropagationClustering (Frey & Dueck 2007): similarity -|p - q|^2, preference the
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

}  // namespace depth_polygon_nav
