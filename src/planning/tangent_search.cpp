#include "depth_polygon_nav/planning/tangent_search.hpp"

#include <cmath>
#include <functional>
#include <utility>

namespace depth_polygon_nav {

namespace {
constexpr double kTwoPi = 2.0 * M_PI;
}  // namespace

TangentSearch::TangentSearch(const ObstacleField& field, TangentGraph& graph, const PlanRequest& request,
                             planning::Clock::time_point t0)
    : field_(field), graph_(graph), req_(request), t0_(t0), serial_(graph.beginSearch()) {
  start_.c = request.start;
  goal_.c = request.goal;
  lists_before_ = graph.listsBuilt();
  // A search pushes about as many entries as the field has edges: with that room the heap rarely moves.
  std::vector<Entry> room;
  room.reserve(field.liveEdges() + 64);
  open_ = std::priority_queue<Entry>(std::less<Entry>(), std::move(room));
  states_.reserve(field.liveEdges() / 8 + 64);
}

Departure& TangentSearch::departure(int list, int dep) {
  if (dep == kGoalDep) return goal_deps_.at(list);
  if (list == kStartList) return start_list_[dep];
  return graph_.departures(list / 2, list % 2 == 0 ? 1 : -1)[dep];
}

Departure* TangentSearch::goalDeparture(int list, const VertexCircle& from, int side) {
  auto it = goal_deps_.find(list);
  if (it == goal_deps_.end()) {
    Departure d;
    Point2 n1, n2;
    if (!tangentLine(from, side, goal_, 1, d.p1, d.p2, n1, n2) || !from.inCone(n1)) {
      d.to = kStart;
    } else {
      d.to = TangentGraph::kGoal;
      d.length = (d.p2 - d.p1).norm();
      d.angle1 = std::atan2(n1.y(), n1.x());
      d.n2 = n2;
    }
    it = goal_deps_.emplace(list, d).first;
  }
  return it->second.to == TangentGraph::kGoal ? &it->second : nullptr;
}

PlanStatus TangentSearch::run(PlanResult& out) {
  states_.push_back({kStart, 1, req_.start, 0.0, 0.0, -1, -1, -1, 0.0});
  graph_.departuresFrom(start_, start_list_);
  expand(0);
  size_t pops = 0;
  while (!open_.empty()) {
    if ((pops++ & 15) == 0 && planning::secondsSince(t0_) > req_.time_budget) return finish(out, PlanStatus::kTimeout);
    const Entry e = open_.top();
    open_.pop();
    Departure& d = departure(e.list, e.dep);
    if (d.closed == serial_) continue;
    // The segment's test first: it is done once per departure, the arc's once per arrival.
    if (!d.checked) {
      ++segment_checks_;
      d.checked = true;
      d.free = field_.segmentFree(d.p1, d.p2, req_.radius);
    }
    if (!d.free) continue;
    const State& parent = states_[e.parent];
    const VertexCircle& pc = node(parent.node);
    if (e.sweep > 0.0 && pc.rho > 0.0 && !arcFree(d, e.dep != kGoalDep && e.list != kStartList, parent, pc, e.sweep))
      continue;
    if (req_.collect_debug) out.explored.push_back({d.p1, d.p2});
    d.closed = serial_;
    states_.push_back({d.to, d.to_side, d.p2, d.angle2(), e.g, e.parent, e.list, e.dep, e.sweep});
    if (d.to == TangentGraph::kGoal) {
      reconstruct(static_cast<int>(states_.size()) - 1, out.path);
      return finish(out, PlanStatus::kOk);
    }
    expand(static_cast<int>(states_.size()) - 1);
  }
  return finish(out, PlanStatus::kNoPath);
}

bool TangentSearch::arcFree(Departure& d, bool keep, const State& from, const VertexCircle& c, double sweep) {
  if (keep)
    for (const auto& [angle, free] : d.arcs)
      if (angle == from.angle) return free;
  ++arc_checks_;
  const bool free = field_.arcFree(ArcSpan{c.c, c.rho, from.angle, sweep, from.side > 0}, req_.radius);
  // A few arrivals per departure are common; arrivals from a start that moves are not worth keeping long.
  if (keep) {
    if (d.arcs.size() >= 4) d.arcs.erase(d.arcs.begin());
    d.arcs.emplace_back(from.angle, free);
  }
  return free;
}

void TangentSearch::expand(int si) {
  const State s = states_[si];
  const VertexCircle c = node(s.node);  // a copy: building a list may move the circles
  const int list = s.node == kStart ? kStartList : TangentGraph::listIndex(s.node, s.side);
  const std::vector<Departure>& deps = s.node == kStart ? start_list_ : graph_.departures(s.node, s.side);
  for (size_t i = 0; i < deps.size(); ++i) consider(s, si, c, list, static_cast<int>(i), deps[i]);
  if (const Departure* g = goalDeparture(list, c, s.side)) consider(s, si, c, list, kGoalDep, *g);
}

void TangentSearch::consider(const State& s, int si, const VertexCircle& c, int list, int dep, const Departure& d) {
  double sweep = 0.0;
  if (s.node != kStart) {
    sweep = wrapTwoPi(s.side > 0 ? d.angle1 - s.angle : s.angle - d.angle1);
    if (sweep > kTwoPi - 1e-9) sweep = 0.0;
    if (sweep > c.max_sweep) return;
  }
  if (d.closed == serial_ || (d.checked && !d.free)) return;
  const double g = s.g + c.rho * sweep + d.length;
  open_.push({g + (d.p2 - req_.goal).norm(), g, si, list, dep, sweep});
  ++pushes_;
}

void TangentSearch::reconstruct(int si, Path& path) {
  std::vector<PathPiece> rev;
  for (int cur = si; states_[cur].parent >= 0; cur = states_[cur].parent) {
    const State& s = states_[cur];
    const State& p = states_[s.parent];
    const Departure& d = departure(s.list, s.dep);
    rev.emplace_back(Segment{d.p1, d.p2});
    const VertexCircle& c = node(p.node);
    if (s.sweep * c.rho > 1e-12) rev.emplace_back(Arc{c.c, c.rho, p.p, d.p1, p.side > 0});
  }
  path.pieces.assign(rev.rbegin(), rev.rend());
}

PlanStatus TangentSearch::finish(PlanResult& out, PlanStatus status) {
  out.stats["states_closed"] = static_cast<double>(states_.size());
  out.stats["entries_pushed"] = static_cast<double>(pushes_);
  out.stats["segment_checks"] = static_cast<double>(segment_checks_);
  out.stats["arc_checks"] = static_cast<double>(arc_checks_);
  out.stats["circles"] = static_cast<double>(graph_.circleCount());
  out.stats["lists_built"] = static_cast<double>(graph_.listsBuilt() - lists_before_);
  return status;
}

}  // namespace depth_polygon_nav
