// DBSCAN (thesis 3.1.4, eq. 3.15-3.16) on 2D points with a uniform grid index, O(n) expected.
//
// Definitions used (those of the thesis and of Daszykowski's dbscan.m):
//   N_eps(p) = { q : |p - q| < eps }  (p itself included)
//   p is a core point  <=>  |N_eps(p)| > N_min, i.e. at least N_min other points strictly closer than eps.
//   Core points p, q are in the same cluster <=> a chain of core points joins them, each step shorter than eps.
//   A non-core point within eps of a core point is a border point and joins the cluster of its nearest core
//   point; every other point is noise (label -1).
// Clusters are numbered 0..k-1 in the order of their first core point in the input.
#pragma once

#include "depth_polygon_nav/clustering/clustering_strategy.hpp"

namespace depth_polygon_nav {

/// Eq. 3.16 with n = 2 and lambda = (max x - min x) (max y - min y) over the finite points:
///   eps = sqrt(lambda N_min Gamma(2) / (m pi)).
/// When lambda is 0 (points on an axis-parallel line) the one-dimensional form of the same formula is used,
/// eps = L N_min Gamma(3/2) / (m sqrt(pi)) with L the longer extent. Returns 0 for fewer than 2 distinct points.
double estimateDbscanEps(const Points2& points, int min_points);

/// Runs DBSCAN with the given eps (> 0) and N_min (>= 0). Non-finite points are noise.
/// Throws InputError for eps <= 0 or an extent so large relative to eps that the grid cannot index it.
ClusteringResult dbscan(const Points2& points, double eps, int min_points);

/// Plugin depth_polygon_nav/DbscanClustering. Parameters:
///   eps         [m]  neighbourhood radius; 0 (default) = estimate per call with eq. 3.16
///   min_points       N_min, default 10 (the thesis's choice)
///   min_eps     [m]  floor for the estimated eps (default 0.001), so duplicate points still cluster
class DbscanClustering : public ClusteringStrategy {
 public:
  ClusteringResult cluster(const Points2& points) const override;

 protected:
  void onInitialize(const ParameterSource& params) override;

 private:
  double eps_ = 0.0;
  int min_points_ = 10;
  double min_eps_ = 0.001;
};

}  // namespace depth_polygon_nav
