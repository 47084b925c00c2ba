#include "depth_polygon_nav/planning/obstacle_field.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace depth_polygon_nav {

namespace {

CleanPolygon cleanPolygon(const Polygon& in) {
  CleanPolygon out;
  out.id = in.id;
  for (const Point2& p : in.vertices) {
    if (!out.vertices.empty() && (p - out.vertices.back()).norm() <= 1e-12 * (1.0 + p.norm())) continue;
    out.vertices.push_back(p);
  }
  while (out.vertices.size() > 1 &&
         (out.vertices.front() - out.vertices.back()).norm() <= 1e-12 * (1.0 + out.vertices.front().norm()))
    out.vertices.pop_back();
  double perimeter = 0.0;
  const size_t n = out.vertices.size();
  for (size_t i = 0; i < n; ++i) perimeter += (out.vertices[(i + 1) % n] - out.vertices[i]).norm();
  const double area2 = n >= 3 ? signedArea2(out.vertices) : 0.0;
  out.degenerate = n < 3 || std::abs(area2) <= 1e-12 * perimeter * perimeter;
  if (!out.degenerate && area2 < 0.0) std::reverse(out.vertices.begin(), out.vertices.end());
  if (!out.degenerate) {
    // Left (or straight) turns only, and the edge directions go round once: no pentagram.
    double turned = 0.0;
    out.convex = true;
    for (size_t i = 0; i < n && out.convex; ++i) {
      const Point2 e0 = out.vertices[(i + 1) % n] - out.vertices[i];
      const Point2 e1 = out.vertices[(i + 2) % n] - out.vertices[(i + 1) % n];
      const double crs = e0.x() * e1.y() - e0.y() * e1.x();
      out.convex = crs >= 0.0;
      turned += std::atan2(crs, e0.dot(e1));
    }
    out.convex = out.convex && std::abs(turned - 2.0 * M_PI) < 1e-6;
  }
  for (const Point2& p : out.vertices) out.box.extend(p);
  return out;
}

uint64_t hashVertices(const Points2& v) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a over the coordinates' bits
  for (const Point2& p : v)
    for (double x : {p.x(), p.y()}) {
      uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
    }
  return h;
}

Box2 segmentBox(const Point2& a, const Point2& b) { return Box2{a.cwiseMin(b), a.cwiseMax(b)}; }

}  // namespace

namespace {
bool usable(const Point2& p) { return isFinite(p) && p.cwiseAbs().maxCoeff() <= kMaxCoordinate; }

/// Why p is not usable.
std::string describeBad(const std::string& what, const Point2& p) {
  if (!isFinite(p)) return what + " is not finite";
  std::ostringstream os;
  os << what << " (" << p.x() << ", " << p.y() << ") is beyond " << kMaxCoordinate << " m";
  return os.str();
}
}  // namespace

std::string findBadInput(const Polygons& polygons, const Point2& start, const Point2& goal, double radius) {
  if (!usable(start)) return describeBad("start", start);
  if (!usable(goal)) return describeBad("goal", goal);
  if (!std::isfinite(radius) || radius < 0.0 || radius > kMaxCoordinate) {
    std::ostringstream os;
    os << "radius must be finite, >= 0 and at most " << kMaxCoordinate << " m";
    return os.str();
  }
  for (size_t i = 0; i < polygons.size(); ++i)
    for (const Point2& p : polygons[i].vertices)
      if (!usable(p))
        return describeBad("a vertex of polygon " + std::to_string(i) + " (id " + std::to_string(polygons[i].id) + ")",
                           p);
  return "";
}

ObstacleField::ObstacleField(const Polygons& polygons, double max_radius, const Points2& extra, bool followed)
    : max_radius_(std::max(0.0, max_radius)), followed_(followed) {
  build(polygons, extra);
}

void ObstacleField::build(const Polygons& polygons, const Points2& extra) {
  polygons_.clear();
  edges_.clear();
  raw_.clear();
  slot_edges_.clear();
  by_hash_.clear();
  free_slots_.clear();
  free_edges_.clear();
  for (const auto& poly : polygons) {
    CleanPolygon c = cleanPolygon(poly);
    if (c.vertices.empty()) continue;
    const int slot = static_cast<int>(polygons_.size());
    slot_edges_.emplace_back();
    forEachEdge(c.vertices, [&](const Point2& a, const Point2& b) {
      slot_edges_.back().push_back(static_cast<int>(edges_.size()));
      edges_.push_back({a, b, slot});
    });
    if (followed_) {
      by_hash_.emplace(hashVertices(poly.vertices), slot);
      raw_.push_back(poly.vertices);
    }
    polygons_.push_back(std::move(c));
  }
  live_edges_ = built_edges_ = edges_.size();
  outside_edges_ = 0;
  updateBounds(extra);

  // Edge grid: about two cells per edge, never smaller than the robot radius (an edge then spans few cells).
  // Polygon grid: about one polygon per cell, and at least two edge cells wide.
  const Box2 area = bounds_;
  const Point2 size = area.max - area.min;
  const double extent = std::max(size.x(), 1e-3) * std::max(size.y(), 1e-3);
  double cell = std::max({std::sqrt(extent / (2.0 * edges_.size() + 1.0)), max_radius_, 1e-3});
  cell = std::max({cell, size.x() / 1024.0, size.y() / 1024.0});
  const double margin = max_radius_ + cell;
  edge_grid_ = UniformGrid(area.grown(margin), cell);
  double coarse = std::max(2.0 * cell, std::sqrt(extent / (polygons_.size() + 1.0)));
  coarse = std::max({coarse, size.x() / 256.0, size.y() / 256.0});
  polygon_grid_ = UniformGrid(area.grown(margin), coarse);

  std::vector<Box2> boxes(edges_.size());
  for (size_t k = 0; k < edges_.size(); ++k) boxes[k] = edgeBox(edges_[k]);
  edge_grid_.assign(boxes);
  boxes.resize(polygons_.size());
  for (size_t s = 0; s < polygons_.size(); ++s) boxes[s] = polygons_[s].box.grown(max_radius_);
  polygon_grid_.assign(boxes);
  stamp_.assign(edges_.size(), 0);
}

Box2 ObstacleField::edgeBox(const Edge& e) const { return segmentBox(e.a, e.b).grown(max_radius_); }

void ObstacleField::updateBounds(const Points2& extra) {
  obstacle_bounds_ = Box2();
  for (const auto& p : polygons_) obstacle_bounds_.extend(p.box);
  bounds_ = obstacle_bounds_;
  for (const Point2& p : extra) bounds_.extend(p);
  if (!bounds_.valid()) bounds_.extend(Point2::Zero());
}

int ObstacleField::addPolygon(const Polygon& polygon) {
  CleanPolygon c = cleanPolygon(polygon);
  if (c.vertices.empty()) return -1;
  const int slot = reuseOrGrow(free_slots_, [&] {
    polygons_.emplace_back();
    raw_.emplace_back();
    slot_edges_.emplace_back();
    return static_cast<int>(polygons_.size()) - 1;
  });
  auto& ids = slot_edges_[slot];
  ids.clear();
  const Box2& area = edge_grid_.area();
  forEachEdge(c.vertices, [&](const Point2& a, const Point2& b) {
    const int e = reuseOrGrow(free_edges_, [&] {
      edges_.emplace_back();
      stamp_.push_back(0);
      return static_cast<int>(edges_.size()) - 1;
    });
    edges_[e] = Edge{a, b, slot};
    edge_grid_.insert(e, edgeBox(edges_[e]));
    if (!area.contains(a) || !area.contains(b)) ++outside_edges_;
    ids.push_back(e);
  });
  live_edges_ += ids.size();
  polygon_grid_.insert(slot, c.box.grown(max_radius_));
  by_hash_.emplace(hashVertices(polygon.vertices), slot);
  raw_[slot] = polygon.vertices;
  polygons_[slot] = std::move(c);
  return slot;
}

void ObstacleField::removePolygon(int slot) {
  const Box2& area = edge_grid_.area();
  for (int e : slot_edges_[slot]) {
    Edge& edge = edges_[e];
    edge_grid_.erase(e, edgeBox(edge));
    if (!area.contains(edge.a) || !area.contains(edge.b)) --outside_edges_;
    edge = Edge{};
    free_edges_.push_back(e);
  }
  live_edges_ -= slot_edges_[slot].size();
  slot_edges_[slot].clear();
  polygon_grid_.erase(slot, polygons_[slot].box.grown(max_radius_));
  const auto range = by_hash_.equal_range(hashVertices(raw_[slot]));
  for (auto it = range.first; it != range.second; ++it)
    if (it->second == slot) {
      by_hash_.erase(it);
      break;
    }
  raw_[slot].clear();
  polygons_[slot] = CleanPolygon{};
  free_slots_.push_back(slot);
}

bool ObstacleField::outgrown() const {
  // Correct either way (the grids clamp); this only keeps the cells about the size they were built for.
  return live_edges_ > 4 * built_edges_ + 256 || 4 * live_edges_ + 256 < built_edges_ ||
         outside_edges_ > live_edges_ / 8 + 64;
}

FieldChange ObstacleField::update(const Polygons& polygons, const Points2& extra) {
  FieldChange change;
  if (!followed_) {
    followed_ = true;
    build(polygons, extra);
    change.rebuilt = true;
    return change;
  }
  std::vector<char> keep(polygons_.size(), 0);
  std::vector<size_t> fresh;
  for (size_t i = 0; i < polygons.size(); ++i) {
    const Points2& v = polygons[i].vertices;
    if (v.empty()) continue;
    int found = -1;
    const auto range = by_hash_.equal_range(hashVertices(v));
    for (auto it = range.first; it != range.second && found < 0; ++it)
      if (!keep[it->second] && raw_[it->second] == v) found = it->second;
    if (found < 0) {
      fresh.push_back(i);
      continue;
    }
    keep[found] = 1;
    polygons_[found].id = polygons[i].id;
  }
  for (size_t s = 0; s < keep.size(); ++s)
    if (!keep[s] && polygons_[s].live()) {
      change.removed.push_back(static_cast<int>(s));
      change.removed_boxes.push_back(polygons_[s].box);
      removePolygon(static_cast<int>(s));
    }
  for (size_t i : fresh) {
    const int slot = addPolygon(polygons[i]);
    if (slot >= 0) change.added.push_back(slot);
  }
  updateBounds(extra);
  if (outgrown()) {
    build(polygons, extra);
    change = FieldChange();
    change.rebuilt = true;
  }
  return change;
}

void ObstacleField::beginQuery() const {
  if (++query_ == 0) {  // the counter wrapped: forget every old mark
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    query_ = 1;
  }
}

// Calls f once per query for each edge of cell c; false when f asked to stop.
template <class F>
bool ObstacleField::visitCell(int c, F& f) const {
  for (const int* it = edge_grid_.begin(c); it != edge_grid_.end(c); ++it) {
    const int e = *it;
    if (stamp_[e] == query_) continue;
    stamp_[e] = query_;
    if (!f(e)) return false;
  }
  return true;
}

template <class F>
bool ObstacleField::forEdgesInBox(const Box2& box, F&& f) const {
  beginQuery();
  const UniformGrid& g = edge_grid_;
  const int i0 = g.cellX(box.min.x()), i1 = g.cellX(box.max.x()), j0 = g.cellY(box.min.y()), j1 = g.cellY(box.max.y());
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (!visitCell(g.index(i, j), f)) return false;
  return true;
}

// Visits the edges of every cell the segment passes through, column by column. The border columns and rows
// reach to infinity, like the clamped boxes stored in them.
template <class F>
bool ObstacleField::forEdgesNearSegment(const Point2& a, const Point2& b, F&& f) const {
  beginQuery();
  const UniformGrid& g = edge_grid_;
  const Point2 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  const int i0 = g.cellX(lo.x()), i1 = g.cellX(hi.x());
  const double dx = b.x() - a.x();
  const double slack = 1e-9 * g.cellSize();
  const double x0 = g.area().min.x(), h = g.cellSize();
  for (int i = i0; i <= i1; ++i) {
    double ylo = lo.y(), yhi = hi.y();
    if (i0 != i1 && dx != 0.0) {
      const double xs = i == 0 ? lo.x() : std::max(lo.x(), x0 + i * h);
      const double xe = i == g.nx() - 1 ? hi.x() : std::min(hi.x(), x0 + (i + 1) * h);
      const double ys = a.y() + (xs - a.x()) / dx * (b.y() - a.y());
      const double ye = a.y() + (xe - a.x()) / dx * (b.y() - a.y());
      ylo = std::max(lo.y(), std::min(ys, ye) - slack);
      yhi = std::min(hi.y(), std::max(ys, ye) + slack);
    }
    for (int j = g.cellY(ylo), j1 = g.cellY(yhi); j <= j1; ++j)
      if (!visitCell(g.index(i, j), f)) return false;
  }
  return true;
}

bool ObstacleField::insideAny(const Point2& p) const {
  const UniformGrid& g = polygon_grid_;
  const int c = g.index(g.cellX(p.x()), g.cellY(p.y()));
  for (const int* it = g.begin(c); it != g.end(c); ++it) {
    const CleanPolygon& poly = polygons_[*it];
    if (poly.degenerate || !poly.box.contains(p)) continue;
    if (pointInPolygon(p, poly.vertices) && pointPolygonBoundaryDistance(p, poly.vertices) > kTolerance) return true;
  }
  return false;
}

bool ObstacleField::pointFree(const Point2& p, double r) const {
  const bool ok = forEdgesInBox(
      Box2{p, p}, [&](int e) { return pointSegmentDistance(p, edges_[e].a, edges_[e].b) >= r - kTolerance; });
  return ok && !insideAny(p);
}

// With r = 0 a segment may run along edges and through vertices; it is blocked only where it enters a
// polygon's interior. Membership changes only at contacts, so test the middle of each piece between them.
bool ObstacleField::touchesOnlyAtBoundary(const Point2& a, const Point2& b, const std::vector<int>& touching) const {
  const Point2 ab = b - a;
  const double l2 = ab.squaredNorm();
  std::vector<double> ts{0.0, 1.0};
  for (int e : touching) {
    const Point2 c = edges_[e].a, cd = edges_[e].b - edges_[e].a;
    if (l2 > 0.0) {
      ts.push_back(std::clamp((c - a).dot(ab) / l2, 0.0, 1.0));
      ts.push_back(std::clamp((edges_[e].b - a).dot(ab) / l2, 0.0, 1.0));
    }
    const double den = ab.x() * cd.y() - ab.y() * cd.x();
    if (den != 0.0) {
      const double t = ((c - a).x() * cd.y() - (c - a).y() * cd.x()) / den;
      if (t > 0.0 && t < 1.0) ts.push_back(t);
    }
  }
  std::sort(ts.begin(), ts.end());
  for (size_t i = 0; i + 1 < ts.size(); ++i)
    if (ts[i + 1] > ts[i] && insideAny(a + 0.5 * (ts[i] + ts[i + 1]) * ab)) return false;
  return !insideAny(0.5 * (a + b));
}

bool ObstacleField::segmentFree(const Point2& a, const Point2& b, double r) const {
  const bool zero = r <= kTolerance;
  // Most edges near the segment's cells lie wholly on one side of its line, farther than r: two dot products
  // settle those before the exact distance.
  const Point2 ab = b - a;
  const double len = ab.norm();
  const Point2 normal = len > 0.0 ? Point2(-ab.y() / len, ab.x() / len) : Point2::Zero();
  const double reach = r + 1e-9 * (1.0 + a.cwiseAbs().maxCoeff() + len);
  std::vector<int> touching;
  const bool ok = forEdgesNearSegment(a, b, [&](int e) {
    const Point2 &c = edges_[e].a, &q = edges_[e].b;
    if (len > 0.0) {
      const double sc = normal.dot(c - a), sq = normal.dot(q - a);
      if ((sc > reach && sq > reach) || (sc < -reach && sq < -reach)) return true;
    }
    const double d = segmentSegmentDistance(a, b, c, q);
    if (d < r - kTolerance) return false;
    if (zero && d <= kTolerance) {
      // Crossing an edge (also of a wall without area) is never allowed, touching it is.
      if (cross(a, b, c) * cross(a, b, q) < 0.0 && cross(c, q, a) * cross(c, q, b) < 0.0) return false;
      touching.push_back(e);
    }
    return true;
  });
  if (!ok) return false;
  if (!zero) return !insideAny(0.5 * (a + b));
  return touchesOnlyAtBoundary(a, b, touching);
}

bool ObstacleField::arcFree(const ArcSpan& arc, double r) const {
  if (arc.radius <= 0.0 || arc.sweep <= 0.0) return pointFree(arc.first(), r);
  const Point2 ext = Point2::Constant(arc.radius);
  const double reach = arc.radius + r + 1e-9 * (1.0 + arc.center.cwiseAbs().maxCoeff() + arc.radius);
  const Point2 first = arc.first(), last = arc.last();
  const bool ok = forEdgesInBox(Box2{arc.center - ext, arc.center + ext}, [&](int e) {
    // An edge farther than radius + r from the centre cannot come within r of the circle.
    if (pointSegmentDistance(arc.center, edges_[e].a, edges_[e].b) > reach) return true;
    return arcSegmentDistance(arc, first, last, edges_[e].a, edges_[e].b) >= r - kTolerance;
  });
  return ok && !insideAny(arc.pointAt(0.5 * arc.sweep));
}

// Every edge within distance m of the piece lies in the piece's box grown by m: grow m until the nearest edge
// found is no farther than m, or the box holds every obstacle.
template <class Exact>
double ObstacleField::nearestEdge(const Box2& box, Exact&& exact) const {
  double d = std::numeric_limits<double>::infinity();
  for (double m = edge_grid_.cellSize();; m *= 4.0) {
    const Box2 query = box.grown(m);
    forEdgesInBox(query, [&](int e) {
      if (boxGap(box, segmentBox(edges_[e].a, edges_[e].b)) < d) d = std::min(d, exact(edges_[e]));
      return true;
    });
    const bool all =
        !obstacle_bounds_.valid() || (query.contains(obstacle_bounds_.min) && query.contains(obstacle_bounds_.max));
    if (d <= m || all) return d;
  }
}

double ObstacleField::clearance(const PathPiece& piece) const {
  if (const auto* s = std::get_if<Segment>(&piece)) {
    if (insideAny(0.5 * (s->from + s->to))) return 0.0;
    return nearestEdge(segmentBox(s->from, s->to),
                       [s](const Edge& e) { return segmentSegmentDistance(s->from, s->to, e.a, e.b); });
  }
  const ArcSpan span = ArcSpan::fromArc(std::get<Arc>(piece));
  if (insideAny(span.pointAt(0.5 * span.sweep))) return 0.0;
  return nearestEdge(Box2{span.center, span.center}.grown(span.radius),
                     [&span](const Edge& e) { return arcSegmentDistance(span, e.a, e.b); });
}

std::vector<int> ObstacleField::edgesNear(const Point2& lo, const Point2& hi) const {
  std::vector<int> out;
  forEdgesInBox(Box2{lo, hi}, [&](int e) {
    out.push_back(e);
    return true;
  });
  return out;
}

double ObstacleField::clearance(const Point2& p) const { return clearance(PathPiece(Segment{p, p})); }

}  // namespace depth_polygon_nav
