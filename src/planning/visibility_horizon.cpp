#include "depth_polygon_nav/planning/visibility_horizon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "depth_polygon_nav/polygon/polygon_ops.hpp"

namespace depth_polygon_nav {

namespace {

constexpr double kBinWidth = 4.0 / VisibilityHorizon::kBins;
constexpr double kOffsetMargin = VisibilityHorizon::kOffsetMargin;

inline double wrapPseudo(double d) {
  if (d > 2.0) return d - 4.0;
  if (d <= -2.0) return d + 4.0;
  return d;
}

// The line at offset o in direction u passes through c + v where u is v turned clockwise by asin(o / |v|):
// u ~ (k x + o y, -o x + k y) with k = sqrt(|v|^2 - o^2). Lifted next to `base`, the lifted angle of v.
inline double shifted(const Point2& v, double base, double o) {
  const double k = std::sqrt(std::max(0.0, v.squaredNorm() - o * o));
  const Point2 u(k * v.x() + o * v.y(), -o * v.x() + k * v.y());
  return base + wrapPseudo(pseudoAngle(u) - base);
}

}  // namespace

void VisibilityHorizon::reset(const Point2& c, double rho, int side, double r, double target_rho) {
  c_ = c;
  o_ = side > 0 ? -rho : rho;
  band_ = r > 2.0 * kOffsetMargin;
  o_lo_ = band_ ? o_ - (r - kOffsetMargin) : o_;
  o_hi_ = band_ ? o_ + (r - kOffsetMargin) : o_;
  keep_out_ = std::max(std::abs(o_lo_), std::abs(o_hi_)) + 1e-3;
  target_rho_ = target_rho;
  scale_ = c.cwiseAbs().maxCoeff() + 1.0;
  bins_.fill(std::numeric_limits<double>::infinity());
  groups_.fill(std::numeric_limits<double>::infinity());
}

void VisibilityHorizon::restrict(const Point2& first, const Point2& last) {
  const double a = pseudoAngle(first);
  double b = pseudoAngle(last);
  if (b < a) b += 4.0;
  cover(b + 1e-9, a + 4.0 - 1e-9, 0.0);
}

// shifted() relative to v.p, moved by `inward` (+1: up, -1: down) far enough to stay inside the band's
// interval. An offset within the margin of 0 turns by at most asin(|o| / D) <= pi / 2 * |o| / D: no rotation.
inline double VisibilityHorizon::turn(const Vertex& v, double o, double inward) const {
  if (std::abs(o) <= 2.0 * kOffsetMargin) return inward * 0.5 * M_PI * std::abs(o) / v.dist;
  return shifted(v.d, v.p, o) - v.p;
}

void VisibilityHorizon::cover(double lo, double hi, double distance) {
  if (!(hi > lo)) return;
  const long first = static_cast<long>(std::ceil(lo / kBinWidth));
  const long last = static_cast<long>(std::floor(hi / kBinWidth)) - 1;
  if (last < first) return;
  const long end = first + std::min<long>(last - first + 1, kBins);
  for (long b = first; b < end;) {
    const int g = static_cast<int>((b & (kBins - 1)) / kGroup);
    const long group_end = b - (b & (kGroup - 1)) + kGroup;  // first bin of the next group
    if ((b & (kGroup - 1)) == 0 && group_end <= end) {
      // A whole group: its largest bin becomes min(largest, distance).
      for (int k = 0; k < kGroup; ++k) bins_[g * kGroup + k] = std::min(bins_[g * kGroup + k], distance);
      groups_[g] = std::min(groups_[g], distance);
    } else {
      // Part of a group: bins only decrease, so the group's old largest value stays an upper bound.
      const long stop = std::min(group_end, end);
      for (long k = b; k < stop; ++k) bins_[k & (kBins - 1)] = std::min(bins_[k & (kBins - 1)], distance);
    }
    b = group_end;
  }
}

// Distance, usability and the band's lifted pseudo-angles of one vertex (its d set).
inline void VisibilityHorizon::place(Vertex& v) const {
  v.dist = v.d.norm();
  v.usable = v.dist > keep_out_;
  if (!v.usable) return;
  v.p = pseudoAngle(v.d);
  if (band_) {
    v.lo = turn(v, o_hi_, 1.0);
    v.hi = turn(v, o_lo_, -1.0);
  } else {
    v.lo = v.hi = o_ == 0.0 ? 0.0 : shifted(v.d, v.p, o_) - v.p;
  }
}

void VisibilityHorizon::addObstacle(const Points2& vertices, bool solid, bool convex, double near) {
  const size_t n = vertices.size();
  vertices_.resize(n);
  if (n == 0) return;
  // A solid ring far from c shows c only its front edges (those facing c); its other edges lie behind them
  // and are skipped with the vertices only they touch. Near c the departure lines run beside c and may see
  // any edge.
  const bool cull = solid && n >= 3 && near > 4.0 * keep_out_;
  for (size_t k = 0; k < n; ++k) vertices_[k].d = vertices[k] - c_;
  if (cull && convex) {
    coverSilhouetteChord();
    return;
  }
  if (cull) markFrontEdges();
  for (Vertex& v : vertices_) {
    v.usable = false;
    if (!cull || v.front) place(v);
  }
  coverEdgeChains(cull);
}

void VisibilityHorizon::coverSilhouetteChord() {
  // The chord between the vertices seen at the extreme directions lies inside the polygon and covers its
  // whole silhouette: an obstacle point as good as its edges, for two vertices' work.
  const size_t n = vertices_.size();
  size_t lo = 0, hi = 0;
  double p = pseudoAngle(vertices_[0].d), p_lo = p, p_hi = p, prev = p;
  for (size_t k = 1; k < n; ++k) {
    const double q = pseudoAngle(vertices_[k].d);
    p += wrapPseudo(q - prev);
    prev = q;
    if (p < p_lo) p_lo = p, lo = k;
    if (p > p_hi) p_hi = p, hi = k;
  }
  place(vertices_[lo]);
  place(vertices_[hi]);
  if (!vertices_[lo].usable || !vertices_[hi].usable) return;
  Interval iv;
  p = vertices_[lo].p;
  if (edgeInterval(static_cast<int>(lo), static_cast<int>(hi), p, iv)) cover(iv.lo + iv.mu, iv.hi - iv.mu, iv.far);
}

void VisibilityHorizon::markFrontEdges() {
  const size_t n = vertices_.size();
  for (Vertex& v : vertices_) v.front = false;
  for (size_t k = 0; k < n; ++k) {
    // Outward normal of a counter-clockwise edge a -> b is (b - a) turned clockwise.
    const size_t next = (k + 1) % n;
    const Point2 e = vertices_[next].d - vertices_[k].d;
    const bool facing = -vertices_[k].d.dot(Point2(e.y(), -e.x())) > 0.0;
    vertices_[k].facing = facing;
    if (facing) vertices_[k].front = vertices_[next].front = true;
  }
}

void VisibilityHorizon::Chain::extend(const Interval& iv) {
  span.lo = edges == 0 ? iv.lo : std::min(span.lo, iv.lo);
  span.hi = edges == 0 ? iv.hi : std::max(span.hi, iv.hi);
  span.far = edges == 0 ? iv.far : std::max(span.far, iv.far);
  span.mu = edges == 0 ? iv.mu : std::max(span.mu, iv.mu);
  ++edges;
}

void VisibilityHorizon::flush(Chain& chain) {
  if (chain.edges > 1) cover(chain.span.lo + chain.span.mu, chain.span.hi - chain.span.mu, chain.span.far);
  chain.edges = 0;
}

void VisibilityHorizon::coverEdgeChains(bool cull) {
  // Each edge covers its own interval with its own distance. Consecutive edges share a vertex, so the union
  // of a chain of them is one interval: covering it too closes the gaps where no single edge covers a whole
  // bin. A single vertex is an edge from itself to itself.
  const size_t n = vertices_.size();
  const size_t edges = n == 2 ? 1 : n;
  auto usable = [&](size_t k) {
    return vertices_[k].usable && vertices_[(k + 1) % n].usable && (!cull || vertices_[k].facing);
  };
  size_t first = 0;  // a chain's first edge: one after an unusable edge, if there is one
  for (size_t k = 0; k < edges; ++k)
    if (!usable((k + edges - 1) % edges)) {
      first = k;
      break;
    }
  Chain chain;
  Interval iv;
  double p = 0.0;
  for (size_t step = 0; step < edges; ++step) {
    const size_t k = (first + step) % edges, next = (k + 1) % n;
    if (!usable(k)) {
      flush(chain);
      continue;
    }
    if (chain.edges == 0) p = vertices_[k].p;
    if (!edgeInterval(static_cast<int>(k), static_cast<int>(next), p, iv)) {
      flush(chain);
      continue;
    }
    cover(iv.lo + iv.mu, iv.hi - iv.mu, iv.far);
    chain.extend(iv);
  }
  flush(chain);
}

// The interval of edge (i, j); `p` is the lifted pseudo-angle of vertex i and becomes that of vertex j.
inline bool VisibilityHorizon::edgeInterval(int i, int j, double& p, Interval& iv) const {
  const Vertex &a = vertices_[i], &b = vertices_[j];
  // Every point of the edge is within half its length of an end: only a long edge needs the exact distance.
  const double half = 0.5 * (b.d - a.d).norm();
  double near = std::min(a.dist, b.dist) - half;
  const double pa = p;
  p = pa + wrapPseudo(b.p - a.p);
  if (!(near > keep_out_)) {
    near = pointSegmentDistance(Point2::Zero(), a.d, b.d);
    if (!(near > keep_out_)) return false;
  }
  iv.far = std::max(a.dist, b.dist);
  // Rounding of the directions grows with the coordinates and shrinks with the distance from c.
  iv.mu = (band_ ? 1e-9 : 1e-6) + 1e-14 * (scale_ + iv.far) / near;
  iv.lo = std::min(pa + a.lo, p + b.lo);
  iv.hi = std::max(pa + a.hi, p + b.hi);
  return true;
}

bool VisibilityHorizon::anyOpen(double lo, double hi, double length) const {
  // limit(b) >= length, unrolled: every bin allows kShortest.
  const double needed = length - kOffsetMargin;
  if (hi - lo >= 4.0 || kShortest >= needed) return true;
  const long first = static_cast<long>(std::floor(lo / kBinWidth));
  const long last = static_cast<long>(std::floor(hi / kBinWidth));
  for (long b = first; b <= last;) {
    const long group_end = b - (b & (kGroup - 1)) + kGroup;
    if (groups_[(b & (kBins - 1)) / kGroup] < needed) {  // nothing in this group is open
      b = group_end;
      continue;
    }
    for (const long stop = std::min(group_end, last + 1); b < stop; ++b)
      if (bins_[b & (kBins - 1)] >= needed) return true;
  }
  return false;
}

bool VisibilityHorizon::mayReachCircle(const Point2& center, double radius) const {
  // A departure ending at a point q of the circle runs along the line at offset o through q: its direction
  // is within asin(radius / d) + asin(|o| / (d - radius)) of the centre's, and asin(x) <= x * pi / 2. A
  // pseudo-angle moves no faster than the angle.
  const Point2 v = center - c_;
  const double d = v.norm(), inner = d - radius;
  if (inner <= std::abs(o_) + 1e-3) return true;
  const double spread = 0.5 * M_PI * (radius / d + std::abs(o_) / inner) + 1e-9 + 1e-14 * (scale_ + d) / inner;
  const double p = pseudoAngle(v);
  return anyOpen(p - spread, p + spread, std::sqrt(inner * inner - o_ * o_));
}

bool VisibilityHorizon::mayLower(const Point2& center, double radius) const {
  // As mayReachCircle, for the band's offsets: an edge covers only bins its lines meet, at its far distance.
  const Point2 v = center - c_;
  const double d = v.norm(), inner = d - radius, o = keep_out_;
  if (inner <= o) return true;
  const double spread = 0.5 * M_PI * (radius / d + o / inner) + 1e-9;
  const double p = pseudoAngle(v);
  if (2.0 * spread >= 4.0) return true;
  const long first = static_cast<long>(std::floor((p - spread) / kBinWidth));
  const long last = static_cast<long>(std::floor((p + spread) / kBinWidth));
  for (long b = first; b <= last;) {
    const long group_end = b - (b & (kGroup - 1)) + kGroup;
    if (groups_[(b & (kBins - 1)) / kGroup] <= inner) {
      b = group_end;
      continue;
    }
    for (const long stop = std::min(group_end, last + 1); b < stop; ++b)
      if (bins_[b & (kBins - 1)] > inner) return true;
  }
  return false;
}

bool VisibilityHorizon::mayReach(const Box2& box) const {
  const double dist = pointBoxDistance(c_, box);
  if (dist <= std::abs(o_) + 1e-3) return true;
  const Point2 corners[4] = {box.min - c_, Point2(box.max.x(), box.min.y()) - c_, box.max - c_,
                             Point2(box.min.x(), box.max.y()) - c_};
  // The box lies in a half-plane seen from c: its corners' directions lift next to the first one's, and the
  // offset lines through its corners bound the directions of the lines through it.
  const double p0 = pseudoAngle(corners[0]);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, far = 0.0;
  for (const Point2& v : corners) {
    const double p = shifted(v, p0 + wrapPseudo(pseudoAngle(v) - p0), o_);
    lo = std::min(lo, p);
    hi = std::max(hi, p);
    far = std::max(far, v.cwiseAbs().maxCoeff());
  }
  const double mu = 1e-9 + 1e-14 * (scale_ + far) / dist;
  return anyOpen(lo - mu, hi + mu, std::sqrt(std::max(0.0, dist * dist - o_ * o_)));
}

}  // namespace depth_polygon_nav
