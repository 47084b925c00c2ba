// The obstacles as every planner sees them: cleaned polygons (duplicate vertices dropped, counter-clockwise),
// their edges in a fine uniform grid and the polygons in a coarse one, and exact clearance tests for points,
// segments and arcs against a disc robot of radius r. The grids only prune which edges are looked at; every
// answer is exact. A field can follow a changed request (update): polygons equal to ones it holds keep their
// slots, the others leave and enter the grids one by one, and the change says which slots moved.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/planning/distance.hpp"
#include "depth_polygon_nav/planning/uniform_grid.hpp"

namespace depth_polygon_nav {

/// A polygon after clean-up. Vertices are counter-clockwise unless the polygon has (almost) no area. A free
/// slot (left by a removed polygon) has no vertices.
struct CleanPolygon {
  int id = -1;
  Points2 vertices;
  bool degenerate = false;  ///< a point, a segment or a zero-area ring: an obstacle without interior
  bool convex = false;      ///< a ring with interior that turns left at every vertex, once around
  Box2 box;
  bool live() const { return !vertices.empty(); }
};

struct Edge {
  Point2 a = Point2::Zero(), b = Point2::Zero();
  int polygon = -1;  ///< index into ObstacleField::polygons(); -1 for a free slot
};

/// What ObstacleField::update changed.
struct FieldChange {
  bool rebuilt = false;             ///< the grids were built anew: slot numbers and cells mean nothing old
  std::vector<int> removed;         ///< slots whose polygon left
  std::vector<Box2> removed_boxes;  ///< and their boxes
  std::vector<int> added;           ///< slots that hold a new polygon
  bool empty() const { return !rebuilt && removed.empty() && added.empty(); }
};

class ObstacleField {
 public:
  /// `max_radius` is the largest robot radius the queries will use (the grid is built for it); `extra`
  /// points (start, goal) widen the bounds. Non-finite vertices must be rejected before (see findBadInput).
  /// `followed`: update() will be called, so the input vertices are kept to recognise unchanged polygons.
  ObstacleField(const Polygons& polygons, double max_radius, const Points2& extra = {}, bool followed = false);

  /// Makes the field hold `polygons` (same rules as the constructor). A polygon whose vertices equal, number
  /// for number, those of one already held keeps its slot; the others are removed and added. The grids are
  /// built anew only when the obstacles outgrow them (or the field was not built to be followed).
  FieldChange update(const Polygons& polygons, const Points2& extra = {});

  /// Polygon slots (free slots have no vertices; a field built by the constructor has none).
  const std::vector<CleanPolygon>& polygons() const { return polygons_; }
  /// Edges; those of free slots have polygon -1.
  const std::vector<Edge>& edges() const { return edges_; }
  /// Bounding box of all vertices and the extra points.
  const Box2& bounds() const { return bounds_; }
  double maxRadius() const { return max_radius_; }
  /// The coarse grid of polygon slots, each under its box grown by maxRadius().
  const UniformGrid& polygonGrid() const { return polygon_grid_; }
  size_t liveEdges() const { return live_edges_; }

  /// At least r from every polygon and outside all of them.
  bool pointFree(const Point2& p, double r) const;
  bool segmentFree(const Point2& a, const Point2& b, double r) const;
  bool arcFree(const ArcSpan& arc, double r) const;
  /// True when p lies in the interior of some polygon (boundary points are outside).
  bool insideAny(const Point2& p) const;
  /// Exact distance from a piece to the nearest polygon (0 inside).
  double clearance(const PathPiece& piece) const;
  double clearance(const Point2& p) const;
  /// Indices of the edges that may lie within max_radius of the box [lo, hi] (a superset).
  std::vector<int> edgesNear(const Point2& lo, const Point2& hi) const;

  /// Rounding allowance of the free tests (m).
  static constexpr double kTolerance = 1e-9;

 private:
  void build(const Polygons& polygons, const Points2& extra);
  int addPolygon(const Polygon& polygon);
  void removePolygon(int slot);
  void updateBounds(const Points2& extra);
  bool outgrown() const;
  Box2 edgeBox(const Edge& e) const;
  void beginQuery() const;
  template <class F>
  bool visitCell(int c, F& f) const;
  template <class F>
  bool forEdgesNearSegment(const Point2& a, const Point2& b, F&& f) const;
  template <class F>
  bool forEdgesInBox(const Box2& box, F&& f) const;
  template <class Exact>
  double nearestEdge(const Box2& box, Exact&& exact) const;
  bool touchesOnlyAtBoundary(const Point2& a, const Point2& b, const std::vector<int>& touching) const;

  std::vector<CleanPolygon> polygons_;
  std::vector<Edge> edges_;
  Box2 bounds_, obstacle_bounds_;
  double max_radius_;
  UniformGrid edge_grid_;     ///< edges under their boxes grown by max_radius_
  UniformGrid polygon_grid_;  ///< polygon slots under their boxes grown by max_radius_
  // Slot bookkeeping for update(): the input vertices of every slot (to recognise unchanged polygons), the
  // edges of every slot, free slots and edges, and the sizes the grids were built for.
  std::vector<Points2> raw_;
  std::vector<std::vector<int>> slot_edges_;
  std::unordered_multimap<uint64_t, int> by_hash_;
  std::vector<int> free_slots_, free_edges_;
  size_t live_edges_ = 0, built_edges_ = 0, outside_edges_ = 0;
  bool followed_ = false;
  mutable std::vector<unsigned> stamp_;
  mutable unsigned query_ = 0;
};

/// An id freed before (the last one first) or, when there is none, the one grow() makes.
template <class Grow>
int reuseOrGrow(std::vector<int>& free, Grow&& grow) {
  if (free.empty()) return grow();
  const int id = free.back();
  free.pop_back();
  return id;
}

/// Largest coordinate or radius (m) a plan request may hold. 100 km is far beyond any map a robot plans on,
/// so a larger number is a mistake (a unit or frame mix-up) and is refused before any geometry is built from
/// it; and it keeps every size the planners derive finite and precise: obstacle grid cell counts, squared
/// distances (1e10) and the rounding margins of the visibility horizon, which grow with the coordinates.
constexpr double kMaxCoordinate = 1e5;

/// A message naming the first non-finite or out-of-range (beyond kMaxCoordinate) number or negative radius in
/// the request, or "" when it is fine.
std::string findBadInput(const Polygons& polygons, const Point2& start, const Point2& goal, double radius);

}  // namespace depth_polygon_nav
