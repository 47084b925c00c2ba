#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/hull/convex_hull.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"

namespace depth_polygon_nav {

namespace {

// Buckets of point indices on a square grid, to visit only the points near an edge's start.
class PointBuckets {
 public:
  PointBuckets(const Points2& points, double cell) : points_(points) {
    min_ = points.front();
    Point2 max = points.front();
    for (const auto& p : points) {
      min_ = min_.cwiseMin(p);
      max = max.cwiseMax(p);
    }
    // No more cells than about 4 per point, whatever max_edge is.
    const Point2 extent = max - min_;
    cell_ = std::max(cell, std::sqrt(extent.x() * extent.y() / (4.0 * static_cast<double>(points.size()))));
    cell_ = std::max(cell_, 1e-9);
    width_ = static_cast<long>(extent.x() / cell_) + 1;
    height_ = static_cast<long>(extent.y() / cell_) + 1;
    start_.assign(static_cast<size_t>(width_ * height_) + 1, 0);
    std::vector<size_t> cell_of(points.size());
    for (size_t k = 0; k < points.size(); ++k) ++start_[(cell_of[k] = cellOf(points[k])) + 1];
    for (size_t c = 0; c + 1 < start_.size(); ++c) start_[c + 1] += start_[c];
    index_.resize(points.size());
    std::vector<size_t> fill(start_.begin(), start_.end() - 1);
    for (size_t k = 0; k < points.size(); ++k) index_[fill[cell_of[k]]++] = k;
  }

  /// Calls f(k) for every point k in the cells that overlap the square of half-side r around c.
  template <class F>
  void forNear(const Point2& c, double r, F&& f) const {
    const long x0 = clampX(std::floor((c.x() - r - min_.x()) / cell_)),
               x1 = clampX(std::floor((c.x() + r - min_.x()) / cell_));
    const long y0 = clampY(std::floor((c.y() - r - min_.y()) / cell_)),
               y1 = clampY(std::floor((c.y() + r - min_.y()) / cell_));
    for (long y = y0; y <= y1; ++y)
      for (long x = x0; x <= x1; ++x) {
        const auto cell = static_cast<size_t>(y * width_ + x);
        for (size_t s = start_[cell]; s < start_[cell + 1]; ++s) f(index_[s]);
      }
  }

 private:
  long clampX(double v) const { return static_cast<long>(std::clamp(v, 0.0, static_cast<double>(width_ - 1))); }
  long clampY(double v) const { return static_cast<long>(std::clamp(v, 0.0, static_cast<double>(height_ - 1))); }
  size_t cellOf(const Point2& p) const {
    const long x = std::min(static_cast<long>((p.x() - min_.x()) / cell_), width_ - 1);
    const long y = std::min(static_cast<long>((p.y() - min_.y()) / cell_), height_ - 1);
    return static_cast<size_t>(y * width_ + x);
  }

  const Points2& points_;
  Point2 min_;
  double cell_ = 1.0;
  long width_ = 1, height_ = 1;
  std::vector<size_t> start_, index_;
};

// Monotone stand-in for the clockwise angle of (dot, cw) in [0, pi]: cheaper than atan2, same order.
double pseudoAngle(double dot, double cw, double length) { return cw >= 0.0 ? 1.0 - dot / length : 3.0; }

}  // namespace

Points2 concaveHull(const Points2& input, double max_edge) {
  const Points2 points = distinctFinitePoints(input);
  Points2 ring = convexHullWithBoundaryPoints(points);
  if (ring.size() < 3) return ring;
  // Carving works with squared lengths: points spread wider than a double can square (about 1e154 m) keep
  // the convex hull, which still holds every point.
  Point2 lo = points.front(), hi = points.front();
  for (const Point2& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (!std::isfinite((hi - lo).squaredNorm())) return ring;
  std::reverse(ring.begin(), ring.end());  // clockwise, as hullfit works: the interior is right of each edge

  const PointBuckets buckets(points, max_edge);
  std::vector<bool> on_hull(points.size(), false);
  {
    std::unordered_map<double, std::vector<size_t>> by_x;  // exact coordinates: the ring holds input points
    for (size_t k = 0; k < points.size(); ++k) by_x[points[k].x()].push_back(k);
    for (const auto& v : ring)
      for (size_t k : by_x[v.x()])
        if (points[k] == v) on_hull[k] = true;
  }

  const double max2 = max_edge * max_edge;
  for (size_t i = 0; i < ring.size();) {
    const size_t j = (i + 1) % ring.size();
    const Point2 a = ring[i], b = ring[j];
    const Point2 ab = b - a;
    const double len2 = ab.squaredNorm();
    if (len2 <= max2) {
      ++i;
      continue;
    }
    // The point with the smallest clockwise angle from a->b (0 .. pi), nearer to a than b is.
    size_t best = points.size();
    double best_angle = std::numeric_limits<double>::infinity(), best_d2 = 0.0;
    buckets.forNear(a, std::sqrt(len2), [&](size_t k) {
      if (on_hull[k]) return;
      const Point2 ac = points[k] - a;
      const double d2 = ac.squaredNorm();
      if (d2 >= len2) return;
      const double cw = ab.y() * ac.x() - ab.x() * ac.y();  // > 0: right of a->b, inside
      const double angle = pseudoAngle(ab.dot(ac), cw, std::sqrt(len2 * d2));
      if (angle > 2.0) return;
      if (angle < best_angle || (angle == best_angle && d2 < best_d2)) {
        best = k;
        best_angle = angle;
        best_d2 = d2;
      }
    });
    if (best == points.size()) {
      ++i;
      continue;
    }
    const Point2 c = points[best];
    // Guard: the two new edges may only meet the ring at a and b.
    if (segmentCrossesRing(ring, a, c, i, i) || segmentCrossesRing(ring, c, b, j, j)) {
      ++i;
      continue;
    }
    ring.insert(ring.begin() + static_cast<long>(i) + 1, c);
    on_hull[best] = true;
    // Stay on i: the new edge a->c may itself be too long.
  }
  std::reverse(ring.begin(), ring.end());
  return ring;
}

void ConcaveHull::onInitialize(const ParameterSource& params) {
  max_edge_ = params.get("max_edge", max_edge_);
  if (!std::isfinite(max_edge_) || max_edge_ <= 0.0)
    throw ParameterError("parameter 'max_edge' must be > 0, got " + std::to_string(max_edge_));
}

Polygon ConcaveHull::hull(const Points2& points) const {
  Polygon poly;
  poly.vertices = concaveHull(points, max_edge_);
  return poly;
}

}  // namespace depth_polygon_nav
