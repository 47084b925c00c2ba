#include "depth_polygon_nav/planning/obstacle_field.hpp"

#include <algorithm>
#include <cmath>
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
  for (const Point2& p : out.vertices) out.box.extend(p);
  return out;
}

}  // namespace

std::string findBadInput(const Polygons& polygons, const Point2& start, const Point2& goal, double radius) {
  // Beyond kMaxPlanningCoordinate the obstacle grid's sizes and squared distances would overflow.
  const auto usable = [](const Point2& p) { return isFinite(p) && p.cwiseAbs().maxCoeff() <= kMaxPlanningCoordinate; };
  if (!usable(start)) return "start is not finite or out of range";
  if (!usable(goal)) return "goal is not finite or out of range";
  if (!std::isfinite(radius) || radius < 0.0 || radius > kMaxPlanningCoordinate)
    return "radius must be finite, >= 0 and in range";
  for (size_t i = 0; i < polygons.size(); ++i)
    for (const Point2& p : polygons[i].vertices)
      if (!usable(p)) {
        std::ostringstream os;
        os << "polygon " << i << " (id " << polygons[i].id << ") has a non-finite or out-of-range vertex";
        return os.str();
      }
  return "";
}

ObstacleField::ObstacleField(const Polygons& polygons, double max_radius, const Points2& extra)
    : max_radius_(std::max(0.0, max_radius)) {
  for (const auto& poly : polygons) {
    CleanPolygon c = cleanPolygon(poly);
    if (c.vertices.empty()) continue;
    const int index = static_cast<int>(polygons_.size());
    const size_t n = c.vertices.size();
    if (n == 1) edges_.push_back({c.vertices[0], c.vertices[0], index});
    if (n == 2) edges_.push_back({c.vertices[0], c.vertices[1], index});
    if (n >= 3)
      for (size_t i = 0; i < n; ++i) edges_.push_back({c.vertices[i], c.vertices[(i + 1) % n], index});
    bounds_.extend(c.box.min);
    bounds_.extend(c.box.max);
    polygons_.push_back(std::move(c));
  }
  for (const Point2& p : extra) bounds_.extend(p);
  if (!bounds_.valid()) bounds_.extend(Point2::Zero());

  // About two cells per edge, never smaller than the robot radius (an edge then spans few cells).
  const Point2 size = bounds_.max - bounds_.min;
  const double area = std::max(size.x(), 1e-3) * std::max(size.y(), 1e-3);
  cell_ = std::max({std::sqrt(area / (2.0 * edges_.size() + 1.0)), max_radius_, 1e-3});
  cell_ = std::max({cell_, size.x() / 1024.0, size.y() / 1024.0});
  const double margin = max_radius_ + cell_;
  origin_ = bounds_.min - Point2::Constant(margin);
  nx_ = static_cast<int>(std::ceil((size.x() + 2 * margin) / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((size.y() + 2 * margin) / cell_)) + 1;

  std::vector<int> count(static_cast<size_t>(nx_) * ny_ + 1, 0);
  auto forCells = [&](const Edge& e, auto&& f) {
    const int i0 = cellX(std::min(e.a.x(), e.b.x()) - max_radius_),
              i1 = cellX(std::max(e.a.x(), e.b.x()) + max_radius_);
    const int j0 = cellY(std::min(e.a.y(), e.b.y()) - max_radius_),
              j1 = cellY(std::max(e.a.y(), e.b.y()) + max_radius_);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) f(j * nx_ + i);
  };
  for (const auto& e : edges_) forCells(e, [&](int c) { ++count[c + 1]; });
  for (size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  cell_start_ = count;
  cell_edges_.assign(count.back(), 0);
  for (size_t k = 0; k < edges_.size(); ++k)
    forCells(edges_[k], [&](int c) { cell_edges_[count[c]++] = static_cast<int>(k); });
  stamp_.assign(edges_.size(), 0);
}

int ObstacleField::cellX(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - origin_.x()) / cell_)), 0, nx_ - 1);
}
int ObstacleField::cellY(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - origin_.y()) / cell_)), 0, ny_ - 1);
}

void ObstacleField::beginQuery() const {
  if (++query_ == 0) {  // the counter wrapped: forget every old mark
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    query_ = 1;
  }
}

// Calls f once per query for each edge of cell (i, j); false when f asked to stop.
template <class F>
bool ObstacleField::visitCell(int i, int j, F& f) const {
  const int c = j * nx_ + i;
  for (int k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
    const int e = cell_edges_[k];
    if (stamp_[e] == query_) continue;
    stamp_[e] = query_;
    if (!f(e)) return false;
  }
  return true;
}

template <class F>
bool ObstacleField::forEdgesInBox(const Point2& lo, const Point2& hi, F&& f) const {
  beginQuery();
  const int i0 = cellX(lo.x()), i1 = cellX(hi.x()), j0 = cellY(lo.y()), j1 = cellY(hi.y());
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i)
      if (!visitCell(i, j, f)) return false;
  return true;
}

// Visits the edges of every cell the segment passes through, column by column.
template <class F>
bool ObstacleField::forEdgesNearSegment(const Point2& a, const Point2& b, F&& f) const {
  beginQuery();
  const Point2 lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  const Point2 top = origin_ + cell_ * Point2(nx_, ny_);
  if (hi.x() < origin_.x() || hi.y() < origin_.y() || lo.x() > top.x() || lo.y() > top.y()) return true;
  const int i0 = cellX(lo.x()), i1 = cellX(hi.x());
  const double dx = b.x() - a.x();
  const double slack = 1e-9 * cell_;
  for (int i = i0; i <= i1; ++i) {
    double ylo = lo.y(), yhi = hi.y();
    if (i0 != i1 && dx != 0.0) {
      const double xs = std::max(lo.x(), origin_.x() + i * cell_), xe = std::min(hi.x(), origin_.x() + (i + 1) * cell_);
      const double ys = a.y() + (xs - a.x()) / dx * (b.y() - a.y());
      const double ye = a.y() + (xe - a.x()) / dx * (b.y() - a.y());
      ylo = std::max(lo.y(), std::min(ys, ye) - slack);
      yhi = std::min(hi.y(), std::max(ys, ye) + slack);
    }
    for (int j = cellY(ylo), j1 = cellY(yhi); j <= j1; ++j)
      if (!visitCell(i, j, f)) return false;
  }
  return true;
}

bool ObstacleField::insideAny(const Point2& p) const {
  for (const auto& poly : polygons_) {
    if (poly.degenerate || !poly.box.contains(p)) continue;
    if (pointInPolygon(p, poly.vertices) && pointPolygonBoundaryDistance(p, poly.vertices) > kTolerance) return true;
  }
  return false;
}

bool ObstacleField::pointFree(const Point2& p, double r) const {
  const bool ok =
      forEdgesInBox(p, p, [&](int e) { return pointSegmentDistance(p, edges_[e].a, edges_[e].b) >= r - kTolerance; });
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
  std::vector<int> touching;
  const bool ok = forEdgesNearSegment(a, b, [&](int e) {
    const double d = segmentSegmentDistance(a, b, edges_[e].a, edges_[e].b);
    if (d < r - kTolerance) return false;
    if (zero && d <= kTolerance) {
      // Crossing an edge (also of a wall without area) is never allowed, touching it is.
      const Point2 &c = edges_[e].a, &q = edges_[e].b;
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
  const bool ok = forEdgesInBox(arc.center - ext, arc.center + ext, [&](int e) {
    return arcSegmentDistance(arc, edges_[e].a, edges_[e].b) >= r - kTolerance;
  });
  return ok && !insideAny(arc.pointAt(0.5 * arc.sweep));
}

namespace {
/// Distance between two axis-aligned boxes: a lower bound of the distance between anything inside them.
double boxGap(const Point2& lo1, const Point2& hi1, const Point2& lo2, const Point2& hi2) {
  const double dx = std::max({0.0, lo2.x() - hi1.x(), lo1.x() - hi2.x()});
  const double dy = std::max({0.0, lo2.y() - hi1.y(), lo1.y() - hi2.y()});
  return std::hypot(dx, dy);
}
}  // namespace

double ObstacleField::clearance(const PathPiece& piece) const {
  double d = std::numeric_limits<double>::infinity();
  // Every edge is looked at, but the exact distance only where the boxes can beat the best so far.
  auto scan = [&](const Point2& lo, const Point2& hi, auto&& exact) {
    for (const auto& e : edges_)
      if (boxGap(lo, hi, e.a.cwiseMin(e.b), e.a.cwiseMax(e.b)) < d) d = std::min(d, exact(e));
  };
  if (const auto* s = std::get_if<Segment>(&piece)) {
    if (insideAny(0.5 * (s->from + s->to))) return 0.0;
    scan(s->from.cwiseMin(s->to), s->from.cwiseMax(s->to),
         [&](const Edge& e) { return segmentSegmentDistance(s->from, s->to, e.a, e.b); });
  } else {
    const ArcSpan span = ArcSpan::fromArc(std::get<Arc>(piece));
    if (insideAny(span.pointAt(0.5 * span.sweep))) return 0.0;
    const Point2 ext = Point2::Constant(span.radius);
    scan(span.center - ext, span.center + ext, [&](const Edge& e) { return arcSegmentDistance(span, e.a, e.b); });
  }
  return d;
}

std::vector<int> ObstacleField::edgesNear(const Point2& lo, const Point2& hi) const {
  std::vector<int> out;
  forEdgesInBox(lo, hi, [&](int e) {
    out.push_back(e);
    return true;
  });
  return out;
}

double ObstacleField::clearance(const Point2& p) const { return clearance(PathPiece(Segment{p, p})); }

}  // namespace depth_polygon_nav
