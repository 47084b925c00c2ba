// The obstacles as every planner sees them: cleaned polygons (duplicate vertices dropped, counter-clockwise),
// their edges in a uniform grid, and exact clearance tests for points, segments and arcs against a disc
// robot of radius r. The grid only prunes which edges are looked at; every answer is exact.
#pragma once

#include <string>
#include <vector>

#include "depth_polygon_nav/planning/distance.hpp"
#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

struct Box2 {
  Point2 min = Point2::Constant(1e300);
  Point2 max = Point2::Constant(-1e300);
  void extend(const Point2& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool contains(const Point2& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
  bool valid() const { return min.x() <= max.x(); }
};

/// A polygon after clean-up. Vertices are counter-clockwise unless the polygon has (almost) no area.
struct CleanPolygon {
  int id = -1;
  Points2 vertices;
  bool degenerate = false;  ///< a point, a segment or a zero-area ring: an obstacle without interior
  Box2 box;
};

struct Edge {
  Point2 a, b;
  int polygon = -1;  ///< index into ObstacleField::polygons()
};

class ObstacleField {
 public:
  /// `max_radius` is the largest robot radius the queries will use (the grid is built for it); `extra`
  /// points (start, goal) widen the bounds. Non-finite vertices must be rejected before (see findBadInput).
  ObstacleField(const Polygons& polygons, double max_radius, const Points2& extra = {});

  const std::vector<CleanPolygon>& polygons() const { return polygons_; }
  const std::vector<Edge>& edges() const { return edges_; }
  /// Bounding box of all vertices and the extra points.
  const Box2& bounds() const { return bounds_; }

  /// At least r from every polygon and outside all of them.
  bool pointFree(const Point2& p, double r) const;
  bool segmentFree(const Point2& a, const Point2& b, double r) const;
  bool arcFree(const ArcSpan& arc, double r) const;
  /// True when p lies in the interior of some polygon (boundary points are outside).
  bool insideAny(const Point2& p) const;
  /// Exact distance from a piece to the nearest polygon (0 inside); looks at every edge.
  double clearance(const PathPiece& piece) const;
  double clearance(const Point2& p) const;
  /// Indices of the edges that may lie within max_radius of the box [lo, hi] (a superset).
  std::vector<int> edgesNear(const Point2& lo, const Point2& hi) const;

  /// Rounding allowance of the free tests (m).
  static constexpr double kTolerance = 1e-9;

 private:
  void beginQuery() const;
  template <class F>
  bool visitCell(int i, int j, F& f) const;
  template <class F>
  bool forEdgesNearSegment(const Point2& a, const Point2& b, F&& f) const;
  template <class F>
  bool forEdgesInBox(const Point2& lo, const Point2& hi, F&& f) const;
  bool touchesOnlyAtBoundary(const Point2& a, const Point2& b, const std::vector<int>& touching) const;
  int cellX(double x) const;
  int cellY(double y) const;

  std::vector<CleanPolygon> polygons_;
  std::vector<Edge> edges_;
  Box2 bounds_;
  double max_radius_;
  // Grid: cell (i, j) holds the edges whose box grown by max_radius overlaps it (CSR layout).
  Point2 origin_ = Point2::Zero();
  double cell_ = 1.0;
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_start_, cell_edges_;
  mutable std::vector<unsigned> stamp_;
  mutable unsigned query_ = 0;
};

/// Largest coordinate or radius a request may hold (m): far beyond any world, small enough that the obstacle
/// grid and squared distances stay finite.
constexpr double kMaxPlanningCoordinate = 1e9;

/// A message naming the first non-finite or out-of-range number or negative radius in the request, or "" when it
/// is fine.
std::string findBadInput(const Polygons& polygons, const Point2& start, const Point2& goal, double radius);

}  // namespace depth_polygon_nav
