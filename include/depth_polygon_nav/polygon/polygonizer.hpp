// The environment-model pipeline of thesis 3.1.4-3.1.6 without ROS: points -> clusters -> one hull per
// cluster -> smoothed polygons, with the time each stage took. The dpn tool and the Polygonizer nodelet both
// run this class, so the offline numbers are the online ones.
#pragma once

#include <cstdint>
#include <memory>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/polygon/smoothing.hpp"
#include "depth_polygon_nav/clustering/clustering_strategy.hpp"
#include "depth_polygon_nav/hull/hull_strategy.hpp"

namespace depth_polygon_nav {

/// What becomes of the points clustering labels noise (clusters below min_cluster_size stay dropped). A thin
/// obstacle (chair leg, post, door edge) leaves fewer stored points than a core point needs, so points within
/// `radius` of each other are grouped and a group of at least `min_points` gets a polygon: the hull of its
/// points, each widened to a square of half side `padding`. A lone point (sensor noise) gets none; a real
/// point the view later sees free is forgotten by the world model, and its polygon with it.
struct NoisePolygonParams {
  double radius = 0.05;    ///< m; noise points this close are one group; 0 = noise gets no polygons
  size_t min_points = 2;   ///< points a group needs for a polygon (>= 1; 1 makes every noise point one)
  double padding = 0.005;  ///< m; each point stands for a square this far around it (half a world cell)
  /// Throws ParameterError naming the bad field.
  void validate() const;
};

/// The settings of the pipeline around its two strategies; the nodelet and `dpn polygonize` read them alike.
struct PolygonizerParams {
  size_t min_cluster_size = 3;      ///< clusters with fewer points get no polygon
  double max_polygon_extent = 0.0;  ///< m; a larger cluster is hulled per square tile of this size; 0 = never
  SmoothingParams smoothing;
  NoisePolygonParams noise;
  /// Throws ParameterError naming the bad field.
  void validate() const;
  /// Keys "min_cluster_size", "max_polygon_extent", "noise_radius", "noise_min_points", "noise_padding" and the
  /// smoothing keys ("min_vertex_distance", "collinear_tolerance", "douglas_peucker_tolerance") of one source;
  /// missing ones keep the defaults. Validated.
  static PolygonizerParams from(const ParameterSource& source);
};

struct PolygonizerTiming {
  double cluster_ms = 0.0;
  double hull_ms = 0.0;
  double smooth_ms = 0.0;
};

struct PolygonizerResult {
  /// Labels for every input point in input order; non-finite input points are labelled -1 (noise).
  ClusteringResult clustering;
  /// One polygon per cluster that has at least min_cluster_size points (or per tile of a cluster larger than
  /// max_extent), then one per group of noise points (NoisePolygonParams; not smoothed: they are small
  /// already); Polygon::id numbers them from 0. Counter-clockwise; 1 or 2 vertices when the points are
  /// all equal or collinear.
  Polygons polygons;
  size_t noise_polygons = 0;  ///< of the polygons, the last ones made from noise points
  PolygonizerTiming time_ms;
};

class Polygonizer {
 public:
  /// min_cluster_size: clusters with fewer points get no polygon (their points stay labelled).
  /// max_extent (m, 0 = off): a cluster whose bounding box is larger is hulled per square tile of that size.
  /// The walls around the robot often form one cluster, and one hull of it would cover the free room inside.
  Polygonizer(std::shared_ptr<const ClusteringStrategy> clustering, std::shared_ptr<const HullStrategy> hull,
              SmoothingParams smoothing = {}, size_t min_cluster_size = 3, double max_extent = 0.0,
              NoisePolygonParams noise = {});
  /// Validates `params` (ParameterError).
  Polygonizer(std::shared_ptr<const ClusteringStrategy> clustering, std::shared_ptr<const HullStrategy> hull,
              const PolygonizerParams& params);

  /// Thread-compatible: run() is const and keeps no state between calls.
  PolygonizerResult run(const Points2& points) const;

  const SmoothingParams& smoothing() const { return smoothing_; }
  size_t minClusterSize() const { return min_cluster_size_; }
  double maxExtent() const { return max_extent_; }
  const NoisePolygonParams& noise() const { return noise_; }

 private:
  /// The cluster itself, or its points per tile when it is larger than max_extent.
  std::vector<Points2> tiles(Points2 cluster) const;
  /// Appends the polygons of the groups of `noise` points.
  void addNoisePolygons(const Points2& noise, PolygonizerResult& result) const;

  std::shared_ptr<const ClusteringStrategy> clustering_;
  std::shared_ptr<const HullStrategy> hull_;
  SmoothingParams smoothing_;
  size_t min_cluster_size_;
  double max_extent_;
  NoisePolygonParams noise_;
};

/// Polygonizer runs that remember the last input and its result. While nothing changes the world model sends the
/// same points again; those get the last result back without clustering or hulling, and a run is deterministic,
/// so it is the result a fresh run would give. Same input means the same Polygonizer and the same points (count
/// and bytes). Thread-compatible: one caller at a time.
class PolygonizerMemo {
 public:
  /// polygonizer->run(points), or the remembered result when both are those of the last call. A run that throws
  /// forgets the last one. The reference is valid until the next call.
  const PolygonizerResult& run(const std::shared_ptr<const Polygonizer>& polygonizer, const Points2& points);
  /// Whether the last run() gave the remembered result.
  bool reused() const { return reused_; }
  /// How many run() calls gave the remembered result.
  uint64_t reuses() const { return reuses_; }

 private:
  std::shared_ptr<const Polygonizer> polygonizer_;  // held: a new one at the old address is still a new one
  Points2 points_;
  PolygonizerResult result_;
  bool reused_ = false;
  uint64_t reuses_ = 0;
};

}  // namespace depth_polygon_nav
