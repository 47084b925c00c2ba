// Exact Euclidean distances between points, segments, arcs and polygons. Used by the planners' collision
// checks and by the independent PathChecker.
#pragma once

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/planning/path.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"  // pointSegmentDistance, segmentsIntersect

namespace depth_polygon_nav {

/// An arc as the distance functions use it: start angle and a non-negative sweep in its direction.
struct ArcSpan {
  Point2 center = Point2::Zero();
  double radius = 0.0;
  double start = 0.0;  ///< angle of the first point (atan2 convention)
  double sweep = 0.0;  ///< in [0, 2*pi]
  bool ccw = true;

  static ArcSpan fromArc(const Arc& a);
  Point2 pointAt(double t) const;  ///< t in [0, sweep]
  Point2 first() const { return pointAt(0.0); }
  Point2 last() const { return pointAt(sweep); }
  /// True when the direction `angle` (from the center) lies within the arc.
  bool containsAngle(double angle, double tol = 1e-12) const;
};

double segmentSegmentDistance(const Point2& a, const Point2& b, const Point2& c, const Point2& d);
double pointArcDistance(const Point2& p, const ArcSpan& arc);
double arcSegmentDistance(const ArcSpan& arc, const Point2& a, const Point2& b);
/// The same, with the arc's end points (arc.first(), arc.last()) computed once by a caller testing many
/// segments against one arc.
double arcSegmentDistance(const ArcSpan& arc, const Point2& first, const Point2& last, const Point2& a,
                          const Point2& b);

/// Even-odd point-in-polygon test; independent of vertex order. Polygons with fewer than 3 vertices
/// contain nothing. Points on the boundary may go either way: combine with a distance test.
bool pointInPolygon(const Point2& p, const Points2& poly);

/// Distance from p to the polygon's boundary (its edges, the closing one included; a 1-vertex polygon is a
/// point, a 2-vertex one a segment).
double pointPolygonBoundaryDistance(const Point2& p, const Points2& poly);

/// Calls f(a, b) for every edge of a polygon's vertices as planners and checker see them: a point, one
/// segment, or the closed ring.
template <class F>
void forEachEdge(const Points2& v, F&& f) {
  const size_t n = v.size();
  if (n == 1) f(v[0], v[0]);
  if (n == 2) f(v[0], v[1]);
  if (n >= 3)
    for (size_t i = 0; i < n; ++i) f(v[i], v[(i + 1) % n]);
}

}  // namespace depth_polygon_nav
