#include "depth_polygon_nav/planning/tangent_graph.hpp"

#include <algorithm>
#include <cmath>

namespace depth_polygon_nav {
namespace {

constexpr double kEps = 1e-9;

/// The convex vertices of one polygon (every vertex that is not a straight pass-through for an obstacle
/// without interior), each with its cone of outward directions.
std::vector<VertexCircle> convexVertexCircles(const CleanPolygon& poly, int slot) {
  std::vector<VertexCircle> out;
  const auto& v = poly.vertices;
  const size_t n = v.size();
  if (n == 1) {
    VertexCircle c;
    c.c = v[0];
    c.polygon = slot;
    out.push_back(c);
    return out;
  }
  for (size_t i = 0; i < n; ++i) {
    const Point2& p = v[i];
    const Point2& prev = v[(i + n - 1) % n];
    const Point2& next = v[(i + 1) % n];
    const Point2 a = (prev - p).normalized(), b = (next - p).normalized();
    const double crs = (-a).x() * b.y() - (-a).y() * b.x();  // turn at p walking prev -> p -> next
    const double dot = a.dot(b);
    const bool spike = dot > 0.0 && std::abs(crs) <= 1e-12;
    const bool convex = (n == 2 || poly.degenerate) ? dot > -1.0 + 1e-12 : crs > 1e-12 || spike;
    if (!convex) continue;
    VertexCircle c;
    c.c = p;
    c.full = false;
    c.polygon = slot;
    c.vertex = static_cast<int>(i);
    c.ea = a;
    c.eb = b;
    c.width = M_PI - std::acos(std::clamp(dot, -1.0, 1.0));
    const Point2 bis = -(a + b);
    const double mid = bis.squaredNorm() > 0.0 ? std::atan2(bis.y(), bis.x()) : 0.0;
    c.start_angle = mid - 0.5 * c.width;
    out.push_back(c);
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

/// Sets the radii of one polygon's circles and their cones. A circle larger than its neighbour's (radius r
/// when the neighbour vertex has none) meets it through a tilted outer tangent, so its cone widens on that
/// side by the tilt; every other tangent must touch inside the cone, where the circle is the grown
/// obstacle's rim.
void setRadii(std::vector<VertexCircle>& circles, const std::vector<double>& radii, const CleanPolygon& poly,
              double r) {
  const int n = static_cast<int>(poly.vertices.size());
  std::vector<double> rho_of(std::max(n, 1), -1.0);
  for (size_t k = 0; k < circles.size(); ++k) {
    circles[k].rho = radii[k];
    if (circles[k].vertex >= 0) rho_of[circles[k].vertex] = radii[k];
  }
  for (auto& c : circles) {
    if (c.full) continue;
    auto tilt = [&](int neighbour) {
      const int k = (neighbour + n) % n;
      const double other = rho_of[k] < 0.0 ? r : rho_of[k];
      const double len = (poly.vertices[k] - c.c).norm();
      return c.rho > other && len > 0.0 ? std::min(1.0, (c.rho - other) / len) : 0.0;
    };
    const double sa = tilt(c.vertex - 1), sb = tilt(c.vertex + 1);
    c.tol_a = sa + kEps;
    c.tol_b = sb + kEps;
    c.max_sweep = c.width + std::asin(sa) + std::asin(sb) + 1e-7;
  }
}

}  // namespace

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

TangentGraph::TangentGraph(const ObstacleField& field, double r, double safety, bool pruning)
    : field_(field),
      r_(r),
      safety_(safety),
      grow_(safety > r + kEps),
      pruning_(pruning),
      max_rho_(std::max(r, grow_ ? safety : r)) {
  update(FieldChange{true, {}, {}, {}});
}

void TangentGraph::resizeSlots() {
  const size_t n = field_.polygons().size();
  if (slot_circles_.size() < n) {
    slot_circles_.resize(n);
    slot_ready_.resize(n, 0);
  }
}

void TangentGraph::update(const FieldChange& change) {
  if (change.empty()) return;
  if (change.rebuilt || !pruning_) {
    // Without the walks' cells nothing tells which lists a change touches.
    circles_.clear();
    free_circles_.clear();
    slot_circles_.assign(field_.polygons().size(), {});
    slot_ready_.assign(field_.polygons().size(), 0);
    lists_.clear();
    cell_lists_.assign(field_.polygonGrid().cellCount(), {});
    cell_dirty_.assign(field_.polygonGrid().cellCount(), 0u);
    return;
  }
  resizeSlots();
  if (++dirty_serial_ == 0) {
    std::fill(cell_dirty_.begin(), cell_dirty_.end(), 0u);
    dirty_serial_ = 1;
  }
  dirty_cells_.clear();
  std::vector<Box2> changed = change.removed_boxes;
  for (size_t k = 0; k < change.removed.size(); ++k) {
    markDirty(change.removed_boxes[k]);
    dropCircles(change.removed[k]);
  }
  for (int slot : change.added) {
    markDirty(field_.polygons()[slot].box);
    dropCircles(slot);
    changed.push_back(field_.polygons()[slot].box);
  }
  if (grow_) {
    // A grown radius depends on every edge within safety + r of the vertex.
    const double reach = safety_ + r_ + kEps;
    const UniformGrid& grid = field_.polygonGrid();
    for (const Box2& box : changed)
      grid.forCells(box.grown(reach + field_.maxRadius()), [&](int i, int j) {
        const int c = grid.index(i, j);
        for (const int* it = grid.begin(c); it != grid.end(c); ++it) {
          const CleanPolygon& poly = field_.polygons()[*it];
          if (!slot_ready_[*it] || boxGap(poly.box, box) > reach) continue;
          dropCircles(*it);
          markDirty(poly.box);
        }
      });
  }
  for (int cell : dirty_cells_) {
    for (const auto& [index, version] : cell_lists_[cell])
      if (lists_[index].version == version && lists_[index].built) dropList(index);
    cell_lists_[cell].clear();
  }
}

void TangentGraph::markDirty(const Box2& box) {
  const UniformGrid& grid = field_.polygonGrid();
  grid.forCells(box.grown(field_.maxRadius()), [&](int i, int j) {
    const int c = grid.index(i, j);
    if (cell_dirty_[c] == dirty_serial_) return;
    cell_dirty_[c] = dirty_serial_;
    dirty_cells_.push_back(c);
  });
}

void TangentGraph::dropList(int index) {
  List& list = lists_[index];
  list.deps.clear();
  list.built = false;
  ++list.version;
}

void TangentGraph::dropCircles(int slot) {
  for (int id : slot_circles_[slot]) {
    dropList(listIndex(id, 1));
    dropList(listIndex(id, -1));
    free_circles_.push_back(id);
  }
  slot_circles_[slot].clear();
  slot_ready_[slot] = 0;
}

void TangentGraph::ensureCircles(int slot) {
  if (slot_ready_[slot]) return;
  const CleanPolygon& poly = field_.polygons()[slot];
  std::vector<VertexCircle> circles = convexVertexCircles(poly, slot);
  std::vector<double> radii;
  for (const auto& c : circles) radii.push_back(grow_ ? safeguardRadius(c, field_, r_, safety_) : r_);
  setRadii(circles, radii, poly, r_);
  for (const auto& c : circles) {
    const int id = reuseOrGrow(free_circles_, [&] {
      circles_.emplace_back();
      lists_.resize(2 * circles_.size());
      return static_cast<int>(circles_.size()) - 1;
    });
    circles_[id] = c;
    slot_circles_[slot].push_back(id);
  }
  slot_ready_[slot] = 1;
}

uint32_t TangentGraph::beginSearch() {
  if (++search_serial_ == 0) {
    for (auto& list : lists_)
      for (auto& d : list.deps) d.closed = 0;
    search_serial_ = 1;
  }
  return search_serial_;
}

std::vector<Departure>& TangentGraph::departures(int id, int side) {
  const int index = listIndex(id, side);
  if (!lists_[index].built) {
    const VertexCircle from = circles_[id];  // build() may add circles
    std::vector<Departure> deps;
    cells_.clear();
    build(from, id, side, deps, &cells_);
    List& list = lists_[index];
    list.deps = std::move(deps);
    list.built = true;
    ++lists_built_;
    if (pruning_)
      for (int cell : cells_) {
        auto& owners = cell_lists_[cell];
        // Forget lists dropped since (their versions moved on) whenever the vector doubles.
        if (owners.size() >= 16 && (owners.size() & (owners.size() - 1)) == 0)
          owners.erase(std::remove_if(owners.begin(), owners.end(),
                                      [&](const auto& o) { return lists_[o.first].version != o.second; }),
                       owners.end());
        owners.emplace_back(index, list.version);
      }
  }
  return lists_[index].deps;
}

void TangentGraph::departuresFrom(const VertexCircle& point, std::vector<Departure>& out) {
  out.clear();
  build(point, -1, 1, out, nullptr);
}

void TangentGraph::build(const VertexCircle& from, int self, int side, std::vector<Departure>& out,
                         std::vector<int>* cells) {
  resizeSlots();
  horizon_.reset(from.c, from.rho, side, r_, max_rho_);
  if (pruning_ && !from.full) restrictToCone(from, side);
  gatherCandidates(from.c, cells);
  for (int slot : candidates_) {
    if (pruning_ && !mayReachSlot(slot)) continue;
    ensureCircles(slot);
    for (int id : slot_circles_[slot])
      if (id != self) addTangents(from, side, id, out);
  }
}

void TangentGraph::restrictToCone(const VertexCircle& from, int side) {
  // Departures leave where the outward direction n1 lies in the cone (widened by its tolerances): along
  // n1 turned a quarter towards the side.
  const double widen = std::asin(std::min(1.0, std::max(from.tol_a, from.tol_b))) + 1e-6;
  if (!(from.width + 2.0 * widen < 2.0 * M_PI - 1e-6)) return;
  const auto along = [&](double a) {
    const Point2 n = from.dir(a);
    return side > 0 ? Point2(-n.y(), n.x()) : Point2(n.y(), -n.x());
  };
  horizon_.restrict(along(from.start_angle - widen), along(from.start_angle + from.width + widen));
}

void TangentGraph::gatherCandidates(const Point2& from, std::vector<int>* cells) {
  const auto& polygons = field_.polygons();
  if (slot_seen_.size() < polygons.size()) slot_seen_.resize(polygons.size(), 0u);
  if (++seen_serial_ == 0) {
    std::fill(slot_seen_.begin(), slot_seen_.end(), 0u);
    seen_serial_ = 1;
  }
  candidates_.clear();
  if (pruning_) {
    const UniformGrid& grid = field_.polygonGrid();
    horizon_.sweep(grid, [&](int cell) {
      if (cells) cells->push_back(cell);
      for (const int* it = grid.begin(cell); it != grid.end(cell); ++it) takeCandidate(*it, from);
    });
  } else {
    for (size_t s = 0; s < polygons.size(); ++s)
      if (polygons[s].live()) takeCandidate(static_cast<int>(s), from);
  }
}

inline void TangentGraph::takeCandidate(int slot, const Point2& from) {
  if (slot_seen_[slot] == seen_serial_) return;
  slot_seen_[slot] = seen_serial_;
  candidates_.push_back(slot);
  const CleanPolygon& poly = field_.polygons()[slot];
  if (pruning_ && horizon_.mayLower(0.5 * (poly.box.min + poly.box.max), 0.5 * (poly.box.max - poly.box.min).norm()))
    horizon_.addObstacle(poly.vertices, !poly.degenerate, poly.convex, pointBoxDistance(from, poly.box));
}

bool TangentGraph::mayReachSlot(int slot) const {
  const Box2& box = field_.polygons()[slot].box;
  return horizon_.mayReachCircle(0.5 * (box.min + box.max), 0.5 * (box.max - box.min).norm() + max_rho_) &&
         horizon_.mayReach(box.grown(max_rho_));
}

void TangentGraph::addTangents(const VertexCircle& from, int side, int id, std::vector<Departure>& out) const {
  const VertexCircle& to = circles_[id];
  if (pruning_ && !horizon_.mayReachCircle(to.c, to.rho)) return;
  for (int to_side : {1, -1}) {
    Point2 p1, p2, n1, n2;
    if (!tangentLine(from, side, to, to_side, p1, p2, n1, n2)) continue;
    if (!from.inCone(n1) || !to.inCone(n2)) continue;
    const double length = (p2 - p1).norm();
    if (pruning_ && horizon_.blocked(p2 - p1, length)) continue;
    Departure d;
    d.to = id;
    d.to_side = to_side;
    d.p1 = p1;
    d.p2 = p2;
    d.length = length;
    d.angle1 = std::atan2(n1.y(), n1.x());
    d.n2 = n2;
    out.push_back(d);
  }
}

std::vector<Circle> TangentGraph::allCircles() {
  resizeSlots();
  std::vector<Circle> out;
  for (size_t s = 0; s < field_.polygons().size(); ++s) {
    if (!field_.polygons()[s].live()) continue;
    ensureCircles(static_cast<int>(s));
    for (int id : slot_circles_[s]) out.push_back({circles_[id].c, circles_[id].rho});
  }
  return out;
}

}  // namespace depth_polygon_nav
