// The graph the tangent planner searches (thesis 4.4.3): circles around the convex polygon vertices and, for
// each circle and side, its departures - the common tangents to the other circles (and, per search, to the
// goal). Everything is built on first use, from the nodes the search expands: a circle's departures only to
// the circles its visibility horizon does not rule out, found by walking the polygon grid outwards from it.
//
// The graph outlives a plan. Each departure list remembers the polygon-grid cells its walk visited; when the
// field changes (ObstacleField::update), a list whose cells meet a changed polygon is dropped, and so are the
// circles of changed polygons (and, with the safeguard, of polygons near them, whose grown radii depend on
// them). Every other list - with the segment and arc tests already done on it - stays valid: a polygon in a
// cell the walk skipped lies behind blockers that have not changed.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "depth_polygon_nav/planning/obstacle_field.hpp"
#include "depth_polygon_nav/planning/planner_strategy.hpp"
#include "depth_polygon_nav/planning/visibility_horizon.hpp"

namespace depth_polygon_nav {

/// A convex vertex grown to a circle, with the cone of outward directions in which a path may touch it.
struct VertexCircle {
  Point2 c = Point2::Zero();
  double rho = 0.0;
  bool full = true;                                 ///< a point obstacle (or start/goal): every direction
  Point2 ea = Point2::Zero(), eb = Point2::Zero();  ///< unit directions to the two neighbours
  double start_angle = 0.0, width = 2.0 * M_PI;     ///< the cone, counter-clockwise from start_angle
  double tol_a = 1e-9, tol_b = 1e-9;                ///< how far n may lean towards ea / eb (sine of the angle)
  double max_sweep = 2.0 * M_PI;
  int polygon = -1, vertex = -1;  ///< where it came from (field slot, vertex index)

  bool inCone(const Point2& n) const { return full || (n.dot(ea) <= tol_a && n.dot(eb) <= tol_b); }
  Point2 dir(double a) const { return Point2(std::cos(a), std::sin(a)); }
};

/// The common tangent leaving circle 1 with it on side s1 (+1: on the left, i.e. moving counter-clockwise
/// around it) and reaching circle 2 with it on side s2; n1, n2 are the outward directions at the tangent
/// points. False when the circles overlap too much for it.
bool tangentLine(const VertexCircle& c1, int s1, const VertexCircle& c2, int s2, Point2& p1, Point2& p2, Point2& n1,
                 Point2& n2);

struct Departure {
  int to = 0;  ///< circle id, or TangentGraph::kGoal
  int to_side = 1;
  Point2 p1 = Point2::Zero(), p2 = Point2::Zero();
  double length = 0.0;
  double angle1 = 0.0;                 ///< outward direction at the first tangent point
  Point2 n2 = Point2::Zero();          ///< outward unit direction at the second, whose angle few pops need
  bool checked = false, free = false;  ///< the segment test, done once while the list lives
  uint32_t closed = 0;                 ///< serial of the search that closed this tangent
  /// Tests of the arc on the departure's circle that leads to it: (angle the arc starts at, free). The arc
  /// stays within the cells the list's walk starts from, so these live as long as the list.
  std::vector<std::pair<double, bool>> arcs;

  double angle2() const { return std::atan2(n2.y(), n2.x()); }
};

class TangentGraph {
 public:
  static constexpr int kGoal = -2;

  /// Circles of radius r; with safety > r grown by the safeguard towards it. Without pruning every list
  /// holds the tangents to every circle (the reference the pruned graph must agree with) and any change of
  /// the field drops them all.
  TangentGraph(const ObstacleField& field, double r, double safety, bool pruning);

  /// Follows a change of the field this graph was built on.
  void update(const FieldChange& change);
  /// Starts a search: returns its serial (for Departure::closed).
  uint32_t beginSearch();

  const VertexCircle& circle(int id) const { return circles_[id]; }
  static int listIndex(int id, int side) { return 2 * id + (side > 0 ? 0 : 1); }
  /// The departures of circle `id` on `side`, built on first use. The reference lives until the next call
  /// that may build a list.
  std::vector<Departure>& departures(int id, int side);
  /// Departures from a free point (start) on side +1 to every circle it may see. Not kept.
  void departuresFrom(const VertexCircle& point, std::vector<Departure>& out);
  /// Every circle (builds those not known yet), for the debug output.
  std::vector<Circle> allCircles();

  size_t circleCount() const { return circles_.size() - free_circles_.size(); }
  size_t listsBuilt() const { return lists_built_; }
  double radius() const { return r_; }

 private:
  struct List {
    bool built = false;
    uint32_t version = 0;
    std::vector<Departure> deps;
  };
  void build(const VertexCircle& from, int self, int side, std::vector<Departure>& out, std::vector<int>* cells);
  // The steps of build(): the horizon told where departures may leave, the polygons it may see gathered
  // (lowering the horizon as they come), then the tangents to their circles.
  void restrictToCone(const VertexCircle& from, int side);
  void gatherCandidates(const Point2& from, std::vector<int>* cells);  ///< into candidates_; cells: those walked
  void takeCandidate(int slot, const Point2& from);
  bool mayReachSlot(int slot) const;  ///< false when no departure can end on a circle of the slot
  void addTangents(const VertexCircle& from, int side, int id, std::vector<Departure>& out) const;
  void ensureCircles(int slot);
  void dropCircles(int slot);
  void dropList(int index);
  void markDirty(const Box2& box);
  void resizeSlots();

  const ObstacleField& field_;
  double r_, safety_;
  bool grow_, pruning_;
  double max_rho_;
  std::vector<VertexCircle> circles_;
  std::vector<int> free_circles_;
  std::vector<std::vector<int>> slot_circles_;
  std::vector<char> slot_ready_;
  std::vector<List> lists_;
  /// Per polygon-grid cell, the lists (index, version) whose walk visited it.
  std::vector<std::vector<std::pair<int, uint32_t>>> cell_lists_;
  std::vector<unsigned> cell_dirty_;
  unsigned dirty_serial_ = 0;
  std::vector<int> dirty_cells_;
  uint32_t search_serial_ = 0;
  size_t lists_built_ = 0;
  // build() scratch
  VisibilityHorizon horizon_;
  std::vector<unsigned> slot_seen_;
  unsigned seen_serial_ = 0;
  std::vector<int> candidates_, cells_;
};

}  // namespace depth_polygon_nav
