// A* of the tangent planner (thesis eq. 4.3-4.5) over "arrived on circle c along tangent t" states, with the
// Euclidean distance to the goal as heuristic (admissible: no path is shorter than the straight line, so
// the first goal state popped is optimal). A state's successors are the departures of its circle and side
// (TangentGraph::departures, built when first expanded) and the tangent to the goal. Arcs and tangents are
// collision-checked lazily, when popped, which checks only what could still beat the optimum; a tangent's
// segment test and the tests of the arcs leading to it are kept with its departure list, so later searches on
// the same graph reuse them.
#pragma once

#include <queue>
#include <unordered_map>
#include <vector>

#include "depth_polygon_nav/planning/planner_common.hpp"
#include "depth_polygon_nav/planning/tangent_graph.hpp"

namespace depth_polygon_nav {

class TangentSearch {
 public:
  TangentSearch(const ObstacleField& field, TangentGraph& graph, const PlanRequest& request,
                planning::Clock::time_point t0);
  /// kOk (path in out.path), kNoPath or kTimeout; fills the search's stats.
  PlanStatus run(PlanResult& out);

 private:
  static constexpr int kStart = -1;      ///< node id of the start point
  static constexpr int kStartList = -1;  ///< list index of the start's departures
  static constexpr int kGoalDep = -1;    ///< departure index of a list's tangent to the goal

  struct State {
    int node, side;
    Point2 p;
    double angle, g;
    int parent, list, dep;
    double sweep;
  };
  struct Entry {
    double f, g;
    int parent, list, dep;
    double sweep;
    bool operator<(const Entry& o) const { return f > o.f || (f == o.f && g < o.g); }
  };

  const VertexCircle& node(int id) const {
    return id == kStart ? start_ : id == TangentGraph::kGoal ? goal_ : graph_.circle(id);
  }
  Departure& departure(int list, int dep);
  /// The tangent from (node, side) to the goal, nullptr when it leaves outside the cone.
  Departure* goalDeparture(int list, const VertexCircle& from, int side);
  /// The arc test before departure d from state `from` on circle c, kept with d when `keep`.
  bool arcFree(Departure& d, bool keep, const State& from, const VertexCircle& c, double sweep);
  void expand(int state);
  void consider(const State& s, int si, const VertexCircle& c, int list, int dep, const Departure& d);
  void reconstruct(int state, Path& path);
  PlanStatus finish(PlanResult& out, PlanStatus status);

  const ObstacleField& field_;
  TangentGraph& graph_;
  const PlanRequest& req_;
  planning::Clock::time_point t0_;
  uint32_t serial_;
  VertexCircle start_, goal_;
  std::vector<Departure> start_list_;
  std::unordered_map<int, Departure> goal_deps_;  ///< per list; to == kStart marks "none"
  std::vector<State> states_;
  std::priority_queue<Entry> open_;
  size_t pushes_ = 0, segment_checks_ = 0, arc_checks_ = 0, lists_before_ = 0;
};

}  // namespace depth_polygon_nav
