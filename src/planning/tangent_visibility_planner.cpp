#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <queue>
#include <unordered_map>

#include "depth_polygon_nav/planning/planner_common.hpp"

namespace depth_polygon_nav {

namespace {

constexpr double kEps = 1e-9;
constexpr double kTwoPi = 2.0 * M_PI;

/// A convex vertex grown to a circle, with the cone of outward directions in which a path may touch it.
struct VertexCircle {
  Point2 c = Point2::Zero();
  double rho = 0.0;
  bool full = true;                                 ///< a point obstacle (or start/goal): every direction
  Point2 ea = Point2::Zero(), eb = Point2::Zero();  ///< unit directions to the two neighbours
  double start_angle = 0.0, width = kTwoPi;         ///< the cone, counter-clockwise from start_angle
  double tol_a = kEps, tol_b = kEps;                ///< how far n may lean towards ea / eb (sine of the angle)
  double max_sweep = kTwoPi;
  int polygon = -1, vertex = -1;  ///< where it came from, to find the neighbours' circles

  bool inCone(const Point2& n) const { return full || (n.dot(ea) <= tol_a && n.dot(eb) <= tol_b); }
  Point2 dir(double a) const { return Point2(std::cos(a), std::sin(a)); }
};

/// Sets every circle's radius and its cone. A circle larger than its neighbour's (radius r when the
/// neighbour vertex has none) meets it through a tilted outer tangent, so its cone widens on that side by
/// the tilt; every other tangent must touch inside the cone, where the circle is the grown obstacle's rim.
void setRadii(std::vector<VertexCircle>& circles, const std::vector<double>& radii, const ObstacleField& field,
              double r) {
  std::map<std::pair<int, int>, double> rho_of;
  for (size_t k = 0; k < circles.size(); ++k) {
    circles[k].rho = radii[k];
    rho_of[{circles[k].polygon, circles[k].vertex}] = radii[k];
  }
  for (auto& c : circles) {
    if (c.full) continue;
    const int n = static_cast<int>(field.polygons()[c.polygon].vertices.size());
    auto tilt = [&](int neighbour) {
      auto it = rho_of.find({c.polygon, (neighbour + n) % n});
      const double other = it == rho_of.end() ? r : it->second;
      const Point2 q = field.polygons()[c.polygon].vertices[(neighbour + n) % n];
      const double len = (q - c.c).norm();
      return c.rho > other && len > 0.0 ? std::min(1.0, (c.rho - other) / len) : 0.0;
    };
    const double sa = tilt(c.vertex - 1), sb = tilt(c.vertex + 1);
    c.tol_a = sa + kEps;
    c.tol_b = sb + kEps;
    c.max_sweep = c.width + std::asin(sa) + std::asin(sb) + 1e-7;
  }
}

std::vector<VertexCircle> convexVertexCircles(const ObstacleField& field) {
  std::vector<VertexCircle> out;
  for (const auto& poly : field.polygons()) {
    const auto& v = poly.vertices;
    const size_t n = v.size();
    if (n == 1) {
      VertexCircle c;
      c.c = v[0];
      out.push_back(c);
      continue;
    }
    for (size_t i = 0; i < n; ++i) {
      const Point2& p = v[i];
      const Point2& prev = v[(i + n - 1) % n];
      const Point2& next = v[(i + 1) % n];
      const Point2 a = (prev - p).normalized(), b = (next - p).normalized();
      const double crs = (-a).x() * b.y() - (-a).y() * b.x();  // turn at p walking prev -> p -> next
      const double dot = a.dot(b);
      const bool spike = dot > 0.0 && std::abs(crs) <= 1e-12;
      bool convex;
      if (n == 2 || poly.degenerate)
        convex = dot > -1.0 + 1e-12;  // every vertex that is not a straight pass-through
      else
        convex = crs > 1e-12 || spike;
      if (!convex) continue;
      VertexCircle c;
      c.c = p;
      c.full = false;
      c.polygon = static_cast<int>(&poly - field.polygons().data());
      c.vertex = static_cast<int>(i);
      c.ea = a;
      c.eb = b;
      c.width = M_PI - std::acos(std::clamp(dot, -1.0, 1.0));
      const Point2 bis = -(a + b);
      const double mid = bis.squaredNorm() > 0.0 ? std::atan2(bis.y(), bis.x()) : 0.0;
      c.start_angle = mid - 0.5 * c.width;
      out.push_back(c);
    }
  }
  return out;
}

/// Thesis 4.4.4: the largest of r', r'/2, ... (>= r) at which the outer part of the grown circle keeps r
/// from every obstacle; r when none does.
double safeguardRadius(const VertexCircle& vc, const ObstacleField& field, double r, double safety) {
  for (double rho = safety; rho > r + kEps; rho *= 0.5) {
    const Point2 ext = Point2::Constant(rho + r);
    const auto edges = field.edgesNear(vc.c - ext, vc.c + ext);
    ArcSpan arc{vc.c, rho, vc.start_angle, vc.width, true};
    bool clear = !field.insideAny(arc.pointAt(0.5 * arc.sweep));
    for (size_t k = 0; clear && k < edges.size(); ++k) {
      const Edge& e = field.edges()[edges[k]];
      if (arcSegmentDistance(arc, e.a, e.b) < r - kEps) clear = false;
      if (!vc.full)
        for (double ang : {vc.start_angle, vc.start_angle + vc.width})
          if (segmentSegmentDistance(vc.c + r * vc.dir(ang), vc.c + rho * vc.dir(ang), e.a, e.b) < r - kEps)
            clear = false;
      for (const Point2& q : {e.a, e.b}) {
        const Point2 d = q - vc.c;
        const double dn = d.norm();
        if (dn > r + kEps && dn < rho - kEps && vc.inCone(d / dn)) clear = false;
      }
    }
    if (clear) return rho;
  }
  return r;
}

/// The common tangent leaving circle 1 with it on side s1 (+1: on the left, i.e. moving counter-clockwise
/// around it) and reaching circle 2 with it on side s2. False when the circles overlap too much for it.
bool tangentLine(const VertexCircle& c1, int s1, const VertexCircle& c2, int s2, Point2& p1, Point2& p2, Point2& n1,
                 Point2& n2) {
  const Point2 d = c2.c - c1.c;
  const double dist = d.norm();
  if (dist <= 1e-12) return false;
  const double sinb = -(s2 * c2.rho - s1 * c1.rho) / dist;
  if (std::abs(sinb) > 1.0) return false;
  const double cosb = std::sqrt(1.0 - sinb * sinb);
  const Point2 w = d / dist;
  const Point2 u(cosb * w.x() - sinb * w.y(), sinb * w.x() + cosb * w.y());
  const Point2 left(-u.y(), u.x());
  n1 = -s1 * left;  // outward direction from the center to the tangent point
  n2 = -s2 * left;
  p1 = c1.c + c1.rho * n1;
  p2 = c2.c + c2.rho * n2;
  return true;
}

struct Departure {
  int to = 0, to_side = 1;
  Point2 p1, p2;
  double length = 0.0;
  double angle1 = 0.0, angle2 = 0.0;  ///< outward directions at the two tangent points
};

/// A* over arrivals: "on circle `node`, side `side`, arrived along departure dep of list dep_list".
class TangentSearch {
 public:
  TangentSearch(const ObstacleField& field, std::vector<VertexCircle> circles, const PlanRequest& req,
                planning::Clock::time_point t0)
      : field_(field), circles_(std::move(circles)), req_(req), t0_(t0) {
    n_ = static_cast<int>(circles_.size());
    VertexCircle s, g;
    s.c = req.start;
    g.c = req.goal;
    circles_.push_back(s);  // index n_: start
    circles_.push_back(g);  // index n_ + 1: goal
    lists_.resize(2 * (n_ + 2));
    built_.assign(lists_.size(), false);
  }

  PlanStatus run(PlanResult& out) {
    states_.push_back({n_, 1, req_.start, 0.0, 0.0, -1, -1, -1, 0.0});
    expand(0);
    size_t pops = 0;
    while (!open_.empty()) {
      if ((++pops & 127) == 0 && planning::secondsSince(t0_) > req_.time_budget)
        return finish(out, PlanStatus::kTimeout);
      const Entry e = open_.top();
      open_.pop();
      const Departure& d = lists_[e.dep_list][e.dep_index];
      const uint64_t key = tangentKey(e.dep_list, d);
      auto& flags = flags_[key];
      if (flags & kClosed) continue;
      const State& parent = states_[e.parent];
      const VertexCircle& pc = circles_[parent.node];
      if (e.sweep > 0.0 && pc.rho > 0.0) {
        ++arc_checks_;
        if (!field_.arcFree(ArcSpan{pc.c, pc.rho, parent.angle, e.sweep, parent.side > 0}, req_.radius)) continue;
      }
      if (!(flags & kChecked)) {
        ++segment_checks_;
        flags |= kChecked | (field_.segmentFree(d.p1, d.p2, req_.radius) ? kFree : 0);
        if ((flags & kFree) && req_.collect_debug) out.explored.push_back({d.p1, d.p2});
      }
      if (!(flags & kFree)) continue;
      flags |= kClosed;
      states_.push_back({d.to, d.to_side, d.p2, d.angle2, e.g, e.parent, e.dep_list, e.dep_index, e.sweep});
      if (d.to == n_ + 1) {
        reconstruct(static_cast<int>(states_.size()) - 1, out.path);
        return finish(out, PlanStatus::kOk);
      }
      expand(static_cast<int>(states_.size()) - 1);
    }
    return finish(out, PlanStatus::kNoPath);
  }

 private:
  static constexpr uint8_t kClosed = 1, kChecked = 2, kFree = 4;

  struct State {
    int node, side;
    Point2 p;
    double angle, g;
    int parent, dep_list, dep_index;
    double sweep;
  };
  struct Entry {
    double f, g;
    int parent, dep_list, dep_index;
    double sweep;
    bool operator<(const Entry& o) const { return f > o.f || (f == o.f && g < o.g); }
  };

  static int listIndex(int node, int side) { return 2 * node + (side > 0 ? 0 : 1); }
  uint64_t tangentKey(int dep_list, const Departure& d) const {
    return static_cast<uint64_t>(dep_list) * static_cast<uint64_t>(2 * (n_ + 2)) + listIndex(d.to, d.to_side);
  }

  const std::vector<Departure>& departures(int node, int side) {
    const int li = listIndex(node, side);
    if (built_[li]) return lists_[li];
    built_[li] = true;
    auto& list = lists_[li];
    const VertexCircle& from = circles_[node];
    auto add = [&](int to, int to_side) {
      Point2 p1, p2, n1, n2;
      if (!tangentLine(from, side, circles_[to], to_side, p1, p2, n1, n2)) return;
      if (!from.inCone(n1) || !circles_[to].inCone(n2)) return;
      list.push_back({to, to_side, p1, p2, (p2 - p1).norm(), std::atan2(n1.y(), n1.x()), std::atan2(n2.y(), n2.x())});
    };
    for (int k = 0; k < n_; ++k) {
      if (k == node) continue;
      add(k, 1);
      add(k, -1);
    }
    add(n_ + 1, 1);
    return list;
  }

  void expand(int si) {
    const State s = states_[si];
    const VertexCircle& c = circles_[s.node];
    const int li = listIndex(s.node, s.side);
    const auto& list = departures(s.node, s.side);
    for (size_t i = 0; i < list.size(); ++i) {
      const Departure& d = list[i];
      double sweep = 0.0;
      if (s.node != n_) {
        sweep = wrapTwoPi(s.side > 0 ? d.angle1 - s.angle : s.angle - d.angle1);
        if (sweep > kTwoPi - 1e-9) sweep = 0.0;
        if (sweep > c.max_sweep) continue;
      }
      auto it = flags_.find(tangentKey(li, d));
      if (it != flags_.end() && (it->second & kClosed || (it->second & kChecked && !(it->second & kFree)))) continue;
      const double g = s.g + c.rho * sweep + d.length;
      open_.push({g + (d.p2 - req_.goal).norm(), g, si, li, static_cast<int>(i), sweep});
      ++pushes_;
    }
  }

  void reconstruct(int si, Path& path) const {
    std::vector<PathPiece> rev;
    for (int cur = si; states_[cur].parent >= 0; cur = states_[cur].parent) {
      const State& s = states_[cur];
      const State& p = states_[s.parent];
      const Departure& d = lists_[s.dep_list][s.dep_index];
      rev.emplace_back(Segment{d.p1, d.p2});
      const VertexCircle& c = circles_[p.node];
      if (s.sweep * c.rho > 1e-12) rev.emplace_back(Arc{c.c, c.rho, p.p, d.p1, p.side > 0});
    }
    path.pieces.assign(rev.rbegin(), rev.rend());
  }

  PlanStatus finish(PlanResult& out, PlanStatus status) {
    out.stats["states_closed"] = static_cast<double>(states_.size());
    out.stats["entries_pushed"] = static_cast<double>(pushes_);
    out.stats["segment_checks"] = static_cast<double>(segment_checks_);
    out.stats["arc_checks"] = static_cast<double>(arc_checks_);
    out.stats["circles"] = n_;
    return status;
  }

  const ObstacleField& field_;
  std::vector<VertexCircle> circles_;
  const PlanRequest& req_;
  planning::Clock::time_point t0_;
  int n_ = 0;
  std::vector<std::vector<Departure>> lists_;
  std::vector<bool> built_;
  std::vector<State> states_;
  std::priority_queue<Entry> open_;
  std::unordered_map<uint64_t, uint8_t> flags_;
  size_t pushes_ = 0, segment_checks_ = 0, arc_checks_ = 0;
};

}  // namespace

void TangentVisibilityPlanner::onInitialize(const ParameterSource& params) {
  safeguard_ = params.get("safeguard", true);
}

PlanResult TangentVisibilityPlanner::plan(const PlanRequest& req) const {
  return planning::runPlanner(req, [&](const ObstacleField& field, planning::Clock::time_point t0, PlanResult& result) {
    const std::vector<VertexCircle> base = convexVertexCircles(field);
    const bool grow = safeguard_ && req.safety_radius > req.radius + kEps;
    for (int attempt = grow ? 0 : 1; attempt < 2; ++attempt) {
      std::vector<VertexCircle> circles = base;
      std::vector<double> radii;
      for (const auto& c : circles)
        radii.push_back(attempt == 0 ? safeguardRadius(c, field, req.radius, req.safety_radius) : req.radius);
      setRadii(circles, radii, field, req.radius);
      result = PlanResult();
      if (req.collect_debug)
        for (const auto& c : circles) result.circles.push_back({c.c, c.rho});
      TangentSearch search(field, std::move(circles), req, t0);
      result.status = search.run(result);
      result.stats["safeguard"] = attempt == 0 ? 1.0 : 0.0;
      if (result.status != PlanStatus::kNoPath) break;
    }
    if (result.status == PlanStatus::kNoPath) result.message = "no collision-free path between start and goal";
    if (result.status == PlanStatus::kTimeout) result.message = "time budget exhausted";
  });
}

}  // namespace depth_polygon_nav
