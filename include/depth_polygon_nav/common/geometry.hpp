// Basic 2D geometry shared by every stage: points, polygons and the line/arc paths the planners return.
// Units are metres, the plane is the world frame's x-y plane (REP-103: x forward, y left, z up).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

namespace depth_polygon_nav {

using Point2 = Eigen::Vector2d;
using Point3 = Eigen::Vector3d;
using Points2 = std::vector<Point2, Eigen::aligned_allocator<Point2>>;

/// A simple polygon given by its vertices; the closing edge from the last vertex back to the first is implied.
/// Vertices are stored counter-clockwise (positive signed area) unless a function says otherwise.
struct Polygon {
  int id = -1;
  Points2 vertices;
};
using Polygons = std::vector<Polygon>;

/// Twice the signed area: positive for counter-clockwise vertex order.
inline double signedArea2(const Points2& v) {
  double a = 0.0;
  for (size_t i = 0, n = v.size(); i < n; ++i) {
    const Point2& p = v[i];
    const Point2& q = v[(i + 1) % n];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a;
}

/// z of the cross product (b - a) x (c - a): > 0 when a, b, c turn left.
inline double cross(const Point2& a, const Point2& b, const Point2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

inline bool isFinite(const Point2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

}  // namespace depth_polygon_nav
