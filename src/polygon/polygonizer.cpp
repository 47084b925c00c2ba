#include "depth_polygon_nav/polygon/polygonizer.hpp"
#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/polygon/noise_groups.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <chrono>
#include <stdexcept>

namespace depth_polygon_nav {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
}  // namespace

void NoisePolygonParams::validate() const {
  if (!(std::isfinite(radius) && radius >= 0.0))
    throw ParameterError("noise_radius: must be >= 0 m (0 = noise gets no polygons), got " + std::to_string(radius));
  if (min_points < 1) throw ParameterError("noise_min_points: must be >= 1, got 0");
  if (!(std::isfinite(padding) && padding >= 0.0))
    throw ParameterError("noise_padding: must be >= 0 m, got " + std::to_string(padding));
}

void PolygonizerParams::validate() const {
  if (min_cluster_size < 1) throw ParameterError("min_cluster_size: must be >= 1, got 0");
  if (!(std::isfinite(max_polygon_extent) && max_polygon_extent >= 0.0))
    throw ParameterError("max_polygon_extent: must be >= 0 m (0 = no tiling), got " +
                         std::to_string(max_polygon_extent));
  smoothing.validate();
  noise.validate();
}

PolygonizerParams PolygonizerParams::from(const ParameterSource& source) {
  PolygonizerParams p;
  const int min_cluster_size = source.get("min_cluster_size", static_cast<int>(p.min_cluster_size));
  if (min_cluster_size < 1)
    throw ParameterError("min_cluster_size: must be >= 1, got " + std::to_string(min_cluster_size));
  p.min_cluster_size = static_cast<size_t>(min_cluster_size);
  p.max_polygon_extent = source.get("max_polygon_extent", p.max_polygon_extent);
  p.smoothing = SmoothingParams::from(source);
  p.noise.radius = source.get("noise_radius", p.noise.radius);
  const int noise_min_points = source.get("noise_min_points", static_cast<int>(p.noise.min_points));
  if (noise_min_points < 1)
    throw ParameterError("noise_min_points: must be >= 1, got " + std::to_string(noise_min_points));
  p.noise.min_points = static_cast<size_t>(noise_min_points);
  p.noise.padding = source.get("noise_padding", p.noise.padding);
  p.validate();
  return p;
}

Polygonizer::Polygonizer(std::shared_ptr<const ClusteringStrategy> clustering, std::shared_ptr<const HullStrategy> hull,
                         const PolygonizerParams& params)
    : Polygonizer(std::move(clustering), std::move(hull), params.smoothing, params.min_cluster_size,
                  params.max_polygon_extent, params.noise) {
  params.validate();
}

Polygonizer::Polygonizer(std::shared_ptr<const ClusteringStrategy> clustering, std::shared_ptr<const HullStrategy> hull,
                         SmoothingParams smoothing, size_t min_cluster_size, double max_extent,
                         NoisePolygonParams noise)
    : clustering_(std::move(clustering)),
      hull_(std::move(hull)),
      smoothing_(smoothing),
      min_cluster_size_(min_cluster_size),
      max_extent_(max_extent),
      noise_(noise) {
  if (!clustering_ || !hull_) throw ParameterError("Polygonizer needs a clustering and a hull strategy");
  if (!(std::isfinite(max_extent_) && max_extent_ >= 0.0))
    throw ParameterError("max_extent must be >= 0 (0 = no tiling), got " + std::to_string(max_extent_));
  smoothing_.validate();
  noise_.validate();
}

std::vector<Points2> Polygonizer::tiles(Points2 cluster) const {
  std::vector<Points2> out;
  Eigen::AlignedBox2d box;
  if (max_extent_ > 0.0)
    for (const auto& p : cluster) box.extend(p);
  if (max_extent_ <= 0.0 || box.sizes().maxCoeff() <= max_extent_) {
    out.push_back(std::move(cluster));
    return out;
  }
  // Square tiles anchored at the box corner; neighbouring tiles' hulls meet within one point spacing,
  // so the pieces still block what the whole cluster blocked, without closing off the space it encloses.
  // Tiles in order of (column, row); the points of a tile in their order in the cluster.
  const Eigen::Array2d span = (box.sizes() / max_extent_).array().floor() + 1.0;
  auto tileOf = [&](const Point2& p) {
    const Eigen::Array2d rel = ((p - box.min()) / max_extent_).array().floor();
    return std::make_pair(std::min(rel.x(), span.x() - 1.0), std::min(rel.y(), span.y() - 1.0));
  };
  if (span.x() * span.y() <= static_cast<double>(cluster.size()) + 16.0) {
    const auto rows = static_cast<size_t>(span.y());
    std::vector<Points2> by_tile(static_cast<size_t>(span.x() * span.y()));
    for (const auto& p : cluster) {
      const auto [c, r] = tileOf(p);
      by_tile[static_cast<size_t>(c) * rows + static_cast<size_t>(r)].push_back(p);
    }
    for (auto& pts : by_tile)
      if (!pts.empty()) out.push_back(std::move(pts));
    return out;
  }
  // More tiles than points (a tiny extent): grouped by sorting instead of one bucket per tile.
  std::vector<std::pair<std::pair<double, double>, size_t>> keyed(cluster.size());
  for (size_t k = 0; k < cluster.size(); ++k) keyed[k] = {tileOf(cluster[k]), k};
  std::sort(keyed.begin(), keyed.end());
  for (size_t k = 0; k < keyed.size(); ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) out.emplace_back();
    out.back().push_back(cluster[keyed[k].second]);
  }
  return out;
}

PolygonizerResult Polygonizer::run(const Points2& points) const {
  PolygonizerResult result;
  // Non-finite points (a bad depth pixel that slipped through) are noise, not an error; the clustering sees
  // only the finite ones (copied only when there are others).
  const bool all_finite = std::all_of(points.begin(), points.end(), [](const Point2& p) { return isFinite(p); });
  Points2 finite;
  std::vector<size_t> finite_index;
  if (!all_finite) {
    for (size_t i = 0; i < points.size(); ++i) {
      if (!isFinite(points[i])) continue;
      finite.push_back(points[i]);
      finite_index.push_back(i);
    }
  }
  const Points2& clustered = all_finite ? points : finite;

  auto t0 = Clock::now();
  ClusteringResult clusters = clustering_->cluster(clustered);
  result.time_ms.cluster_ms = msSince(t0);

  result.clustering.clusters = clusters.clusters;
  result.clustering.eps = clusters.eps;
  if (clusters.labels.size() != clustered.size())
    throw std::logic_error("clustering returned " + std::to_string(clusters.labels.size()) + " labels for " +
                           std::to_string(clustered.size()) + " points");
  const auto count = static_cast<size_t>(std::max(clusters.clusters, 0));
  std::vector<size_t> sizes(count, 0);
  for (int label : clusters.labels)
    if (label >= 0) ++sizes.at(static_cast<size_t>(label));
  std::vector<Points2> members(count);
  for (size_t c = 0; c < count; ++c) members[c].reserve(sizes[c]);
  for (size_t k = 0; k < clustered.size(); ++k)
    if (clusters.labels[k] >= 0) members[static_cast<size_t>(clusters.labels[k])].push_back(clustered[k]);
  Points2 noise;
  for (size_t k = 0; k < clustered.size(); ++k)
    if (clusters.labels[k] < 0) noise.push_back(clustered[k]);
  if (all_finite) {
    result.clustering.labels = std::move(clusters.labels);
  } else {
    result.clustering.labels.assign(points.size(), -1);
    for (size_t k = 0; k < finite.size(); ++k) result.clustering.labels[finite_index[k]] = clusters.labels[k];
  }

  t0 = Clock::now();
  for (size_t c = 0; c < members.size(); ++c) {
    if (members[c].size() < min_cluster_size_ || members[c].empty()) continue;
    for (const Points2& part : tiles(std::move(members[c]))) {
      Polygon poly = hull_->hull(part);
      poly.id = static_cast<int>(result.polygons.size());
      result.polygons.push_back(std::move(poly));
    }
  }
  double hull_ms = msSince(t0);

  t0 = Clock::now();
  for (auto& poly : result.polygons) poly.vertices = smoothPolygon(poly.vertices, smoothing_);
  result.time_ms.smooth_ms = msSince(t0);

  t0 = Clock::now();
  addNoisePolygons(noise, result);
  result.time_ms.hull_ms = hull_ms + msSince(t0);
  return result;
}

const PolygonizerResult& PolygonizerMemo::run(const std::shared_ptr<const Polygonizer>& polygonizer,
                                              const Points2& points) {
  if (!polygonizer) throw std::invalid_argument("PolygonizerMemo::run: no polygonizer");
  // Bytes, not values: a NaN equals itself here, and a run on the same bytes gives the same result.
  reused_ = polygonizer == polygonizer_ && points.size() == points_.size() &&
            (points.empty() || std::memcmp(points.data(), points_.data(), points.size() * sizeof(Point2)) == 0);
  if (reused_) {
    ++reuses_;
    return result_;
  }
  polygonizer_.reset();  // a throw below leaves nothing to reuse
  result_ = polygonizer->run(points);
  points_ = points;
  polygonizer_ = polygonizer;
  return result_;
}

void Polygonizer::addNoisePolygons(const Points2& noise, PolygonizerResult& result) const {
  if (!(noise_.radius > 0.0)) return;
  for (Points2& group : groupNearbyPoints(noise, noise_.radius, noise_.min_points)) {
    for (const Points2& part : tiles(std::move(group))) {
      Polygon poly = hull_->hull(paddedCorners(part, noise_.padding));
      poly.id = static_cast<int>(result.polygons.size());
      result.polygons.push_back(std::move(poly));
      ++result.noise_polygons;
    }
  }
}

}  // namespace depth_polygon_nav
