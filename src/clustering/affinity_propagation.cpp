#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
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

namespace {

/// The messages of affinity propagation over n points, as row-major n x n matrices.
struct Messages {
  size_t n;
  std::vector<double> s, r, a;  ///< similarities (preference on the diagonal), responsibilities, availabilities
  double evidence(size_t k) const { return r[k * n + k] + a[k * n + k]; }  ///< > 0: k is an exemplar
};

/// -|p - q|^2 between the finite points, the preference (the median of the others unless given) on the
/// diagonal, and tiny deterministic noise that breaks the ties of symmetric or duplicate points, which
/// otherwise oscillate.
std::vector<double> similarities(const Points2& points, const std::vector<size_t>& idx,
                                 const std::optional<double>& given_preference) {
  const size_t n = idx.size();
  std::vector<double> s(n * n), off_diagonal;
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < n; ++k) {
      s[i * n + k] = -(points[idx[i]] - points[idx[k]]).squaredNorm();
      if (i != k) off_diagonal.push_back(s[i * n + k]);
    }
  std::nth_element(off_diagonal.begin(), off_diagonal.begin() + static_cast<long>(off_diagonal.size() / 2),
                   off_diagonal.end());
  const double preference = given_preference.value_or(off_diagonal[off_diagonal.size() / 2]);
  std::mt19937 rng(0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double scale = 1e-300;
  for (double v : s) scale = std::max(scale, std::abs(v));
  for (size_t i = 0; i < n; ++i) s[i * n + i] = preference;
  for (double& v : s) v += 1e-12 * scale * unit(rng);
  return s;
}

void updateResponsibilities(Messages& m, double damping) {
  const size_t n = m.n;
  for (size_t i = 0; i < n; ++i) {
    double best = -std::numeric_limits<double>::infinity(), second = best;
    size_t best_k = 0;
    for (size_t k = 0; k < n; ++k) {
      const double v = m.a[i * n + k] + m.s[i * n + k];
      if (v > best) {
        second = best;
        best = v;
        best_k = k;
      } else if (v > second) {
        second = v;
      }
    }
    for (size_t k = 0; k < n; ++k) {
      const double fresh = m.s[i * n + k] - (k == best_k ? second : best);
      m.r[i * n + k] = damping * m.r[i * n + k] + (1.0 - damping) * fresh;
    }
  }
}

void updateAvailabilities(Messages& m, double damping) {
  const size_t n = m.n;
  const std::vector<double>& r = m.r;
  for (size_t k = 0; k < n; ++k) {
    double positive = 0.0;
    for (size_t i = 0; i < n; ++i)
      if (i != k) positive += std::max(0.0, r[i * n + k]);
    for (size_t i = 0; i < n; ++i) {
      const double fresh = i == k ? positive : std::min(0.0, r[k * n + k] + positive - std::max(0.0, r[i * n + k]));
      m.a[i * n + k] = damping * m.a[i * n + k] + (1.0 - damping) * fresh;
    }
  }
}

/// Sets which points are exemplars now; true when that (non-empty) set is the one it was.
bool exemplarsStayed(const Messages& m, std::vector<bool>& exemplar) {
  bool same = true, any = false;
  for (size_t k = 0; k < m.n; ++k) {
    const bool e = m.evidence(k) > 0.0;
    same = same && e == exemplar[k];
    any = any || e;
    exemplar[k] = e;
  }
  return same && any;
}

/// The exemplars; when no point became one, the strongest candidate alone.
std::vector<size_t> centres(const Messages& m, const std::vector<bool>& exemplar) {
  std::vector<size_t> out;
  for (size_t k = 0; k < m.n; ++k)
    if (exemplar[k]) out.push_back(k);
  if (!out.empty()) return out;
  size_t best = 0;
  for (size_t k = 1; k < m.n; ++k)
    if (m.evidence(k) > m.evidence(best)) best = k;
  return {best};
}

/// Each point joins its most similar exemplar (noise-free similarity, first exemplar on a tie), exemplars
/// included, so identical exemplars collapse into one cluster.
void joinExemplars(const Points2& points, const std::vector<size_t>& idx, const std::vector<size_t>& centres,
                   std::vector<int>& labels) {
  for (size_t i = 0; i < idx.size(); ++i) {
    int label = 0;
    double best = -std::numeric_limits<double>::infinity();
    for (size_t c = 0; c < centres.size(); ++c) {
      const double v = -(points[idx[i]] - points[idx[centres[c]]]).squaredNorm();
      if (v > best) {
        best = v;
        label = static_cast<int>(c);
      }
    }
    labels[idx[i]] = label;
  }
}

}  // namespace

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
  Messages m{n, similarities(points, idx, preference_), std::vector<double>(n * n, 0.0),
             std::vector<double>(n * n, 0.0)};
  std::vector<bool> exemplar(n, false);
  // Converged when the exemplar set stays the same for convergence_iterations rounds.
  int stable = 0;
  for (int it = 0; it < max_iterations_ && stable < convergence_iterations_; ++it) {
    updateResponsibilities(m, damping_);
    updateAvailabilities(m, damping_);
    stable = exemplarsStayed(m, exemplar) ? stable + 1 : 0;
  }
  joinExemplars(points, idx, centres(m, exemplar), result.labels);
  result.clusters = compactLabels(result.labels);
  return result;
}

}  // namespace depth_polygon_nav
