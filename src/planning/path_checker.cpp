#include "depth_polygon_nav/planning/path_checker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "depth_polygon_nav/planning/distance.hpp"

namespace depth_polygon_nav {

PathChecker::PathChecker(Polygons polygons, double tolerance) : polygons_(std::move(polygons)), tol_(tolerance) {}

bool PathChecker::strictlyInside(const Point2& p, const Points2& poly) const {
  return pointInPolygon(p, poly) && pointPolygonBoundaryDistance(p, poly) > tol_;
}

// Membership in a polygon can only change where the piece touches its boundary, so the piece is cut at
// every contact and the middle of each part is tested.
bool PathChecker::segmentEntersPolygon(const Segment& s, const Points2& poly) const {
  const Point2 a = s.from, ab = s.to - s.from;
  const double l2 = ab.squaredNorm();
  std::vector<double> ts{0.0, 1.0};
  auto project = [&](const Point2& p) {
    if (l2 > 0.0) ts.push_back(std::clamp((p - a).dot(ab) / l2, 0.0, 1.0));
  };
  forEachEdge(poly, [&](const Point2& c, const Point2& d) {
    if (segmentSegmentDistance(s.from, s.to, c, d) > tol_) return;
    project(c);
    project(d);
    const Point2 cd = d - c;
    const double den = ab.x() * cd.y() - ab.y() * cd.x();
    if (den != 0.0) {
      const double t = ((c - a).x() * cd.y() - (c - a).y() * cd.x()) / den;
      if (t >= 0.0 && t <= 1.0) ts.push_back(t);
    }
  });
  std::sort(ts.begin(), ts.end());
  for (size_t i = 0; i + 1 < ts.size(); ++i) {
    if (ts[i + 1] - ts[i] <= 0.0) continue;
    if (strictlyInside(a + 0.5 * (ts[i] + ts[i + 1]) * ab, poly)) return true;
  }
  return ts.size() == 2 && l2 == 0.0 && strictlyInside(a, poly);
}

bool PathChecker::arcEntersPolygon(const Arc& arc, const Points2& poly) const {
  const ArcSpan span = ArcSpan::fromArc(arc);
  std::vector<double> ts{0.0, span.sweep};
  auto addAngle = [&](double ang) {
    const double t = wrapTwoPi(span.ccw ? ang - span.start : span.start - ang);
    if (t <= span.sweep) ts.push_back(t);
  };
  forEachEdge(poly, [&](const Point2& c, const Point2& d) {
    if (arcSegmentDistance(span, c, d) > tol_) return;
    for (const Point2& p : {c, d}) {
      const Point2 v = p - span.center;
      if (v.squaredNorm() > 0.0) addAngle(std::atan2(v.y(), v.x()));
    }
    const Point2 cd = d - c, f = c - span.center;
    const double A = cd.squaredNorm(), B = 2.0 * f.dot(cd), C = f.squaredNorm() - span.radius * span.radius;
    const double disc = B * B - 4.0 * A * C;
    if (A > 0.0 && disc >= 0.0) {
      for (double t : {(-B - std::sqrt(disc)) / (2.0 * A), (-B + std::sqrt(disc)) / (2.0 * A)}) {
        if (t < 0.0 || t > 1.0) continue;
        const Point2 q = f + t * cd;
        addAngle(std::atan2(q.y(), q.x()));
      }
    }
  });
  std::sort(ts.begin(), ts.end());
  for (size_t i = 0; i + 1 < ts.size(); ++i) {
    if (ts[i + 1] - ts[i] <= 0.0) continue;
    if (strictlyInside(span.pointAt(0.5 * (ts[i] + ts[i + 1])), poly)) return true;
  }
  return span.sweep == 0.0 && strictlyInside(span.first(), poly);
}

bool PathChecker::entersObstacle(const PathPiece& piece) const {
  for (const auto& poly : polygons_) {
    const auto& v = poly.vertices;
    if (const auto* s = std::get_if<Segment>(&piece)) {
      if (v.size() >= 3 && segmentEntersPolygon(*s, v)) return true;
      // Passing through an edge (not just touching it) crosses the obstacle, also one without area.
      bool crosses = false;
      forEachEdge(v, [&](const Point2& c, const Point2& d) {
        const double o1 = cross(s->from, s->to, c), o2 = cross(s->from, s->to, d);
        const double o3 = cross(c, d, s->from), o4 = cross(c, d, s->to);
        crosses |= o1 * o2 < 0.0 && o3 * o4 < 0.0;
      });
      if (crosses) return true;
    } else if (v.size() >= 3 && arcEntersPolygon(std::get<Arc>(piece), v)) {
      return true;
    }
  }
  return false;
}

double PathChecker::clearance(const PathPiece& piece) const {
  if (entersObstacle(piece)) return 0.0;
  double d = std::numeric_limits<double>::infinity();
  for (const auto& poly : polygons_) {
    if (const auto* s = std::get_if<Segment>(&piece)) {
      forEachEdge(poly.vertices, [&](const Point2& c, const Point2& e) {
        d = std::min(d, segmentSegmentDistance(s->from, s->to, c, e));
      });
    } else {
      const ArcSpan span = ArcSpan::fromArc(std::get<Arc>(piece));
      forEachEdge(poly.vertices,
                  [&](const Point2& c, const Point2& e) { d = std::min(d, arcSegmentDistance(span, c, e)); });
    }
  }
  return d;
}

double PathChecker::clearance(const Point2& p) const { return clearance(PathPiece(Segment{p, p})); }

PathCheckReport PathChecker::check(const Path& path, const Point2& start, const Point2& goal, double radius) const {
  PathCheckReport r;
  auto fail = [&](int piece, const std::string& what) {
    r.valid = false;
    r.piece = piece;
    r.problem = what;
    return r;
  };
  const double join_tol = 1e-6;
  if (path.empty()) {
    r.clearance = clearance(start);
    if (entersObstacle(PathPiece(Segment{start, start}))) {
      r.clearance = 0.0;
      return fail(-1, "start lies inside an obstacle");
    }
    if ((start - goal).norm() > join_tol) return fail(-1, "empty path between distinct start and goal");
  } else {
    if ((path.start() - start).norm() > join_tol) return fail(0, "path does not begin at the start");
    if ((path.end() - goal).norm() > join_tol)
      return fail(static_cast<int>(path.pieces.size()) - 1, "path does not end at the goal");
    r.clearance = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < path.pieces.size(); ++i) {
      const auto& piece = path.pieces[i];
      if (i > 0 && (pieceEnd(path.pieces[i - 1]) - pieceStart(piece)).norm() > join_tol)
        return fail(static_cast<int>(i), "gap before piece " + std::to_string(i));
      if (const auto* a = std::get_if<Arc>(&piece)) {
        if (!(a->radius >= 0.0) || std::abs((a->from - a->center).norm() - a->radius) > join_tol ||
            std::abs((a->to - a->center).norm() - a->radius) > join_tol)
          return fail(static_cast<int>(i), "arc " + std::to_string(i) + " ends are not on its circle");
      }
      if (entersObstacle(piece)) {
        r.clearance = 0.0;
        return fail(static_cast<int>(i), "piece " + std::to_string(i) + " enters an obstacle");
      }
      const double c = clearance(piece);
      if (c < r.clearance) {
        r.clearance = c;
        r.piece = static_cast<int>(i);
      }
    }
  }
  if (r.clearance < radius - tol_) {
    std::ostringstream os;
    os << "clearance " << r.clearance << " < radius " << radius;
    if (r.piece >= 0) os << " at piece " << r.piece;
    r.problem = os.str();
    r.valid = false;
    return r;
  }
  r.valid = true;
  r.piece = -1;
  return r;
}

}  // namespace depth_polygon_nav
