#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/clustering/affinity_propagation.hpp"
#include "depth_polygon_nav/clustering/cluster_labels.hpp"

namespace depth_polygon_nav {

void AffinityPropagationClustering::onInitialize(const ParameterSource& params) {
  max_points_ = params.get("max_points", max_points_);
  damping_ = params.get("damping", damping_);
  max_iterations_ = params.get("max_iterations", max_iterations_);
  convergence_iterations_ = params.get("convergence_iterations", convergence_iterations_);
  preference_ = params.getDouble("preference");
  if (max_points_ < 1) throw ParameterError("parameter 'max_points' must be >= 1, got " + std::to_string(max_points_));
  if (!(damping_ >= 0.5 && damping_ < 1.0))
    throw ParameterError("parameter 'damping' must be in [0.5, 1), got " + std::to_string(damping_));
  if (max_iterations_ < 1 || convergence_iterations_ < 1)
    throw ParameterError("parameters 'max_iterations' and 'convergence_iterations' must be >= 1");
  if (preference_ && !std::isfinite(*preference_)) throw ParameterError("parameter 'preference' must be finite");
}

ClusteringResult AffinityPropagationClustering::cluster(const Points2& points) const {
  ClusteringResult result;
  result.labels.assign(points.size(), -1);
  const std::vector<size_t> idx = finiteIndices(points);
  const size_t n = idx.size();
  if (n > static_cast<size_t>(max_points_))
    throw InputError("AffinityPropagation: " + std::to_string(n) + " points is more than max_points = " +
                     std::to_string(max_points_) + " (the method needs O(N^2) memory and time per iteration)");
  if (n == 0) return result;
  if (n == 1) {
    result.labels[idx[0]] = 0;
    result.clusters = 1;
    return result;
  }

  std::vector<double> s(n * n), r(n * n, 0.0), a(n * n, 0.0);
  std::vector<double> off_diagonal;
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < n; ++k) {
      s[i * n + k] = -(points[idx[i]] - points[idx[k]]).squaredNorm();
      if (i != k) off_diagonal.push_back(s[i * n + k]);
    }
  std::nth_element(off_diagonal.begin(), off_diagonal.begin() + static_cast<long>(off_diagonal.size() / 2),
                   off_diagonal.end());
  const double preference = preference_.value_or(off_diagonal[off_diagonal.size() / 2]);
  // Tiny deterministic noise breaks the ties of symmetric or duplicate points, which otherwise oscillate.
  std::mt19937 rng(0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double scale = 1e-300;
  for (double v : s) scale = std::max(scale, std::abs(v));
  for (size_t i = 0; i < n; ++i) s[i * n + i] = preference;
  for (double& v : s) v += 1e-12 * scale * unit(rng);

  std::vector<bool> exemplar(n, false);
  int stable = 0;
  for (int it = 0; it < max_iterations_ && stable < convergence_iterations_; ++it) {
    for (size_t i = 0; i < n; ++i) {  // responsibilities
      double best = -std::numeric_limits<double>::infinity(), second = best;
      size_t best_k = 0;
      for (size_t k = 0; k < n; ++k) {
        const double v = a[i * n + k] + s[i * n + k];
        if (v > best) {
          second = best;
          best = v;
          best_k = k;
        } else if (v > second) {
          second = v;
        }
      }
      for (size_t k = 0; k < n; ++k) {
        const double fresh = s[i * n + k] - (k == best_k ? second : best);
        r[i * n + k] = damping_ * r[i * n + k] + (1.0 - damping_) * fresh;
      }
    }
    for (size_t k = 0; k < n; ++k) {  // availabilities
      double positive = 0.0;
      for (size_t i = 0; i < n; ++i)
        if (i != k) positive += std::max(0.0, r[i * n + k]);
      for (size_t i = 0; i < n; ++i) {
        const double fresh = i == k ? positive : std::min(0.0, r[k * n + k] + positive - std::max(0.0, r[i * n + k]));
        a[i * n + k] = damping_ * a[i * n + k] + (1.0 - damping_) * fresh;
      }
    }
    // Converged when the (non-empty) exemplar set stays the same for convergence_iterations rounds.
    bool same = true, any = false;
    for (size_t k = 0; k < n; ++k) {
      const bool e = r[k * n + k] + a[k * n + k] > 0.0;
      same = same && e == exemplar[k];
      any = any || e;
      exemplar[k] = e;
    }
    stable = same && any ? stable + 1 : 0;
  }

  std::vector<size_t> centres;
  for (size_t k = 0; k < n; ++k)
    if (exemplar[k]) centres.push_back(k);
  if (centres.empty()) {  // no point became an exemplar: one cluster around the strongest candidate
    size_t best = 0;
    for (size_t k = 1; k < n; ++k)
      if (r[k * n + k] + a[k * n + k] > r[best * n + best] + a[best * n + best]) best = k;
    centres.push_back(best);
  }
  // Each point joins its most similar exemplar (noise-free similarity, first exemplar on a tie), exemplars
  // included, so identical exemplars collapse into one cluster.
  for (size_t i = 0; i < n; ++i) {
    int label = 0;
    double best = -std::numeric_limits<double>::infinity();
    for (size_t c = 0; c < centres.size(); ++c) {
      const double v = -(points[idx[i]] - points[idx[centres[c]]]).squaredNorm();
      if (v > best) {
        best = v;
        label = static_cast<int>(c);
      }
    }
    result.labels[idx[i]] = label;
  }
  result.clusters = compactLabels(result.labels);
  return result;
}

}  // namespace depth_polygon_nav
