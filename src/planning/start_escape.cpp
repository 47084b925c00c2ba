#include "depth_polygon_nav/planning/start_escape.hpp"

#include <algorithm>
#include <limits>

#include "depth_polygon_nav/planning/distance.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"

namespace depth_polygon_nav {

namespace {
constexpr double kBeyond = 1e-3;  // m past the planned radius, so the planner sees the escaped start as free

/// The nearest boundary point of all polygons to p, and whether p lies inside one.
std::pair<Point2, bool> nearestObstaclePoint(const Polygons& polygons, const Point2& p) {
  Point2 best = p;
  double best_d = std::numeric_limits<double>::infinity();
  bool inside = false;
  for (const Polygon& poly : polygons) {
    inside = inside || pointInPolygon(p, poly.vertices);
    forEachEdge(poly.vertices, [&](const Point2& a, const Point2& b) {
      const Point2 ab = b - a;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const Point2 q = a + t * ab;
      if ((q - p).norm() < best_d) {
        best_d = (q - p).norm();
        best = q;
      }
    });
  }
  return {best, inside};
}

double segmentClearance(const Polygons& polygons, const Point2& a, const Point2& b) {
  double c = std::numeric_limits<double>::infinity();
  for (const Polygon& poly : polygons)
    forEachEdge(poly.vertices,
                [&](const Point2& u, const Point2& v) { c = std::min(c, segmentSegmentDistance(a, b, u, v)); });
  return c;
}
}  // namespace

std::optional<StartEscape> startEscape(const Polygons& polygons, const Point2& start, double planned_radius,
                                       double robot_radius) {
  const auto [nearest, inside] = nearestObstaclePoint(polygons, start);
  const double clearance = (start - nearest).norm();
  if (inside || !(clearance < planned_radius) || clearance < robot_radius || !(clearance > 0.0)) return std::nullopt;
  const Point2 to = nearest + (start - nearest) / clearance * (planned_radius + kBeyond);
  const double way = segmentClearance(polygons, start, to);
  const auto [end_nearest, end_inside] = nearestObstaclePoint(polygons, to);
  if (way < robot_radius || end_inside || (to - end_nearest).norm() < planned_radius) return std::nullopt;
  return StartEscape{to, way};
}

PlanResult planWithEscape(const PlannerStrategy& planner, PlanRequest request, double robot_radius) {
  const std::optional<StartEscape> escape = startEscape(request.polygons, request.start, request.radius, robot_radius);
  if (!escape) return planner.plan(request);
  const Point2 start = request.start;
  request.start = escape->to;
  PlanResult r = planner.plan(request);
  if (r.status != PlanStatus::kOk) return r;
  Path path;
  path.addSegment(start, escape->to);
  path.pieces.insert(path.pieces.end(), r.path.pieces.begin(), r.path.pieces.end());
  r.path = std::move(path);
  r.length += (escape->to - start).norm();
  r.clearance = std::min(r.clearance, escape->clearance);
  return r;
}

}  // namespace depth_polygon_nav
