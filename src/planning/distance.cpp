#include "depth_polygon_nav/planning/distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace depth_polygon_nav {

ArcSpan ArcSpan::fromArc(const Arc& a) {
  ArcSpan s;
  s.center = a.center;
  s.radius = a.radius;
  s.start = a.startAngle();
  s.sweep = a.sweep();
  s.ccw = a.ccw;
  return s;
}

Point2 ArcSpan::pointAt(double t) const {
  const double ang = start + (ccw ? t : -t);
  return center + radius * Point2(std::cos(ang), std::sin(ang));
}

bool ArcSpan::containsAngle(double angle, double tol) const {
  const double d = wrapTwoPi(ccw ? angle - start : start - angle);
  return d <= sweep + tol || d >= 2.0 * M_PI - tol;
}

double segmentSegmentDistance(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  if (segmentsIntersect(a, b, c, d)) return 0.0;
  return std::min(std::min(pointSegmentDistance(a, c, d), pointSegmentDistance(b, c, d)),
                  std::min(pointSegmentDistance(c, a, b), pointSegmentDistance(d, a, b)));
}

namespace {
// pointArcDistance with the arc's ends given (the values first() and last() return).
double pointArcDistance(const Point2& p, const ArcSpan& arc, const Point2& first, const Point2& last) {
  const Point2 v = p - arc.center;
  const double r = v.norm();
  if (arc.radius <= 0.0) return r;
  if (r > 0.0 && arc.containsAngle(std::atan2(v.y(), v.x()))) return std::abs(r - arc.radius);
  if (r == 0.0) return arc.radius;
  return std::min((p - first).norm(), (p - last).norm());
}
}  // namespace

double pointArcDistance(const Point2& p, const ArcSpan& arc) {
  return pointArcDistance(p, arc, arc.first(), arc.last());
}

double arcSegmentDistance(const ArcSpan& arc, const Point2& a, const Point2& b) {
  if (arc.radius <= 0.0) return pointSegmentDistance(arc.center, a, b);
  return arcSegmentDistance(arc, arc.first(), arc.last(), a, b);
}

double arcSegmentDistance(const ArcSpan& arc, const Point2& first, const Point2& last, const Point2& a,
                          const Point2& b) {
  if (arc.radius <= 0.0) return pointSegmentDistance(arc.center, a, b);
  const Point2 ab = b - a;
  const double len = ab.norm();
  if (len <= 0.0) return pointArcDistance(a, arc, first, last);
  // Candidates: the arc's ends against the segment, the segment's ends against the arc, the two circle
  // points where the distance to the segment's line is extremal, and crossings of circle and segment.
  double d = std::min(std::min(pointSegmentDistance(first, a, b), pointSegmentDistance(last, a, b)),
                      std::min(pointArcDistance(a, arc, first, last), pointArcDistance(b, arc, first, last)));
  const Point2 u = ab / len;
  const Point2 n(-u.y(), u.x());
  for (double sgn : {1.0, -1.0}) {
    const Point2 dir = sgn * n;
    if (arc.containsAngle(std::atan2(dir.y(), dir.x())))
      d = std::min(d, pointSegmentDistance(arc.center + arc.radius * dir, a, b));
  }
  // |a + t*ab - c|^2 = rho^2, t in [0, 1]
  const Point2 f = a - arc.center;
  const double A = ab.squaredNorm(), B = 2.0 * f.dot(ab), C = f.squaredNorm() - arc.radius * arc.radius;
  const double disc = B * B - 4.0 * A * C;
  if (disc >= 0.0) {
    const double sq = std::sqrt(disc);
    for (double t : {(-B - sq) / (2.0 * A), (-B + sq) / (2.0 * A)}) {
      if (t < 0.0 || t > 1.0) continue;
      const Point2 q = f + t * ab;
      if (arc.containsAngle(std::atan2(q.y(), q.x()))) return 0.0;
    }
  }
  return d;
}

bool pointInPolygon(const Point2& p, const Points2& poly) {
  const size_t n = poly.size();
  if (n < 3) return false;
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2& a = poly[i];
    const Point2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

double pointPolygonBoundaryDistance(const Point2& p, const Points2& poly) {
  const size_t n = poly.size();
  if (n == 0) return std::numeric_limits<double>::infinity();
  if (n == 1) return (p - poly[0]).norm();
  double d = std::numeric_limits<double>::infinity();
  const size_t edges = n == 2 ? 1 : n;
  for (size_t i = 0; i < edges; ++i) d = std::min(d, pointSegmentDistance(p, poly[i], poly[(i + 1) % n]));
  return d;
}

}  // namespace depth_polygon_nav
