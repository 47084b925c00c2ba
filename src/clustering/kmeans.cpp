#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "depth_polygon_nav/clustering/kmeans.hpp"
#include "depth_polygon_nav/clustering/cluster_labels.hpp"

namespace depth_polygon_nav {

void KMeansClustering::onInitialize(const ParameterSource& params) {
  k_ = params.get("k", k_);
  seed_ = static_cast<uint32_t>(params.get("seed", static_cast<int>(seed_)));
  max_iterations_ = params.get("max_iterations", max_iterations_);
  if (k_ < 1) throw ParameterError("parameter 'k' must be >= 1, got " + std::to_string(k_));
  if (max_iterations_ < 1)
    throw ParameterError("parameter 'max_iterations' must be >= 1, got " + std::to_string(max_iterations_));
}

ClusteringResult KMeansClustering::cluster(const Points2& points) const {
  ClusteringResult result;
  result.labels.assign(points.size(), -1);
  const std::vector<size_t> idx = finiteIndices(points);
  if (idx.empty()) return result;

  const size_t k = std::min(static_cast<size_t>(k_), idx.size());
  std::mt19937 rng(seed_);
  // k-means++: each next centre drawn with probability proportional to the squared distance to the nearest.
  Points2 centres;
  centres.push_back(points[idx[std::uniform_int_distribution<size_t>(0, idx.size() - 1)(rng)]]);
  std::vector<double> d2(idx.size(), std::numeric_limits<double>::infinity());
  while (centres.size() < k) {
    double total = 0.0;
    for (size_t j = 0; j < idx.size(); ++j) {
      d2[j] = std::min(d2[j], (points[idx[j]] - centres.back()).squaredNorm());
      total += d2[j];
    }
    if (total <= 0.0) break;  // fewer distinct points than k
    double r = std::uniform_real_distribution<double>(0.0, total)(rng);
    size_t pick = idx.size() - 1;
    for (size_t j = 0; j < idx.size(); ++j) {
      r -= d2[j];
      if (r < 0.0) {
        pick = j;
        break;
      }
    }
    centres.push_back(points[idx[pick]]);
  }

  std::vector<int> label(idx.size(), -1);
  for (int it = 0; it < max_iterations_; ++it) {
    bool changed = false;
    for (size_t j = 0; j < idx.size(); ++j) {
      int best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (size_t c = 0; c < centres.size(); ++c) {
        const double d = (points[idx[j]] - centres[c]).squaredNorm();
        if (d < best_d) {
          best_d = d;
          best = static_cast<int>(c);
        }
      }
      if (label[j] != best) {
        label[j] = best;
        changed = true;
      }
    }
    if (!changed) break;
    Points2 sum(centres.size(), Point2::Zero());
    std::vector<size_t> count(centres.size(), 0);
    for (size_t j = 0; j < idx.size(); ++j) {
      sum[static_cast<size_t>(label[j])] += points[idx[j]];
      ++count[static_cast<size_t>(label[j])];
    }
    for (size_t c = 0; c < centres.size(); ++c)
      if (count[c] > 0) centres[c] = sum[c] / static_cast<double>(count[c]);
  }
  for (size_t j = 0; j < idx.size(); ++j) result.labels[idx[j]] = label[j];
  result.clusters = compactLabels(result.labels);
  return result;
}

}  // namespace depth_polygon_nav
