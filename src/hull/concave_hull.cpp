#include <algorithm>
#include <cmath>
#include <string>
#include <cstdint>
#include <vector>

#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/hull/point_grid.hpp"
#include "depth_polygon_nav/polygon/indexed_ring.hpp"

namespace depth_polygon_nav {

namespace {

// Monotone stand-in for the clockwise angle of (dot, cw) in [0, pi]: cheaper than atan2, same order.
double pseudoAngle(double dot, double cw, double length) { return cw >= 0.0 ? 1.0 - dot / length : 3.0; }

// Rounding of pseudoAngle stays far below this (its terms are bounded by 1).
constexpr double kAngleSlack = 1e-12;

// hullfit's carving on the point grid, the ring clockwise (interior to the right of each edge) as hullfit works.
class Carver {
 public:
  Carver(const PointGrid& grid, const std::vector<uint32_t>& clockwise, double max_edge)
      : grid_(grid), points_(grid.points()), max2_(max_edge * max_edge), start_(clockwise.front()) {
    ring_.reset(points_, clockwise, grid.layout());
    on_ring_.assign(points_.size(), 0);
    for (uint32_t v : clockwise) on_ring_[v] = 1;
    visited_.assign(grid.layout().cells(), 0);
  }

  // Edge by edge from the start; after an insertion the same edge start again (the new edge may be too long).
  void run() {
    for (uint32_t v = start_;;) {
      const uint32_t w = ring_.next(v);
      const Point2 &a = points_[v], &b = points_[w];
      if ((b - a).squaredNorm() > max2_) {
        const uint32_t c = nextVertex(a, b);
        // Guard: the two new edges may only meet the ring at a and b.
        if (c != kNone && !ring_.crosses(a, points_[c], v, v) && !ring_.crosses(points_[c], b, w, w)) {
          ring_.insertAfter(v, c);
          on_ring_[c] = 1;
          continue;
        }
      }
      if (w == start_) break;
      v = w;
    }
  }

  Points2 counterClockwise() const {
    Points2 out = ring_.vertices(start_);
    std::reverse(out.begin(), out.end());
    return out;
  }

 private:
  static constexpr uint32_t kNone = IndexedRing::kNone;

  // The point not on the ring with the smallest clockwise angle from a->b at a (0 .. pi) that is nearer to a
  // than b is; equal angles: the nearer, then the lower slot. Searched in widening regions around a->b (local
  // frame: s along a->b, t inwards) that hold every point with a pseudo-angle up to tau, until the best point
  // found is below tau: nothing outside can beat it. Once a point is found, the next region is the one just
  // large enough for it, so a search takes two regions when the first holds a point, each scanned once.
  uint32_t nextVertex(const Point2& a, const Point2& b) {
    const Point2 ab = b - a;
    const double len2 = ab.squaredNorm(), len = std::sqrt(len2);
    const Point2 u = ab / len, w(u.y(), -u.x());
    const double m = grid_.layout().margin();
    uint32_t best = kNone;
    double best_angle = HUGE_VAL, best_d2 = 0.0;
    double cos_floor = -1.0;  // a point whose cosine is surely below this cannot beat the best so far
    auto consider = [&](uint32_t k) {
      if (on_ring_[k]) return;
      const Point2 ac = points_[k] - a;
      const double cw = ab.y() * ac.x() - ab.x() * ac.y();  // >= 0: right of a->b, inside
      if (!(cw >= 0.0)) return;
      const double d2 = ac.squaredNorm();
      if (d2 >= len2) return;
      const double dot = ab.dot(ac);
      if (cos_floor > 0.0 && (dot <= 0.0 || dot * dot < cos_floor * cos_floor * (len2 * d2))) return;
      const double angle = pseudoAngle(dot, cw, std::sqrt(len2 * d2));
      if (angle < best_angle || (angle == best_angle && (d2 < best_d2 || (d2 == best_d2 && k < best)))) {
        best = k;
        best_angle = angle;
        best_d2 = d2;
        cos_floor = 1.0 - best_angle - kAngleSlack;
      }
    };
    if (++search_ == 0) {  // the stamps wrapped around
      std::fill(visited_.begin(), visited_.end(), 0);
      search_ = 1;
    }
    auto scan = [&](size_t cell) {
      if (visited_[cell] == search_) return false;
      visited_[cell] = search_;
      for (uint32_t k = grid_.begin(cell); k < grid_.end(cell); ++k) consider(k);
      return false;
    };
    // First a sliver half a cell high at the far end: tau = 1 - cos(atan(t0)), written to keep its digits.
    const double t0 = std::min(1.0, 0.5 * grid_.layout().cellSize() / len), root = std::sqrt(1.0 + t0 * t0);
    double tau = t0 * t0 / (root * (root + 1.0));
    for (;;) {
      Point2 region[4];
      if (tau <= 1.0 - std::sqrt(0.5)) {  // up to 45 degrees: a trapezoid over the wedge
        const double slope = std::sqrt(tau * (2.0 - tau)) / (1.0 - tau);
        region[0] = local(a, u, w, -m, -m);
        region[1] = local(a, u, w, len + m, -m);
        region[2] = local(a, u, w, len + m, (len + m) * slope + m);
        region[3] = local(a, u, w, -m, m);
      } else {  // up to 90 degrees: the square ahead; beyond: the half disc's box
        const double back = tau <= 1.0 ? m : len + m;
        region[0] = local(a, u, w, -back, -m);
        region[1] = local(a, u, w, len + m, -m);
        region[2] = local(a, u, w, len + m, len + m);
        region[3] = local(a, u, w, -back, len + m);
      }
      grid_.layout().forCellsCovering(region, 4, scan);
      if (tau > 1.0 || (best != kNone && best_angle + kAngleSlack < tau)) break;
      // 16: four times the angle; the floor keeps a sliver that held nothing from staying empty forever.
      tau = best != kNone ? best_angle + 2.0 * kAngleSlack : std::min(2.0, std::max(16.0 * tau, 1e-9));
      if (tau > 1.0) tau = 2.0;
    }
    return best;
  }

  static Point2 local(const Point2& a, const Point2& u, const Point2& w, double s, double t) {
    return a + s * u + t * w;
  }

  const PointGrid& grid_;
  const Points2& points_;
  const double max2_;
  const uint32_t start_;
  IndexedRing ring_;
  std::vector<uint8_t> on_ring_;
  std::vector<uint32_t> visited_;  ///< per cell, the search that last scanned it
  uint32_t search_ = 0;
};

}  // namespace

Points2 concaveHull(const Points2& input, double max_edge) {
  const PointGrid grid(input);
  std::vector<uint32_t> ring = grid.convexRing();
  // Carving works with squared lengths: points spread wider than a double can square (about 1e154 m) keep
  // the convex hull, which still holds every point.
  if (ring.size() < 3 || !grid.finiteExtent()) {
    Points2 out;
    for (uint32_t s : ring) out.push_back(grid.points()[s]);
    return out;
  }
  std::reverse(ring.begin(), ring.end());  // clockwise
  Carver carver(grid, ring, max_edge);
  carver.run();
  return carver.counterClockwise();
}

void ConcaveHull::onInitialize(const ParameterSource& params) {
  max_edge_ = params.get("max_edge", max_edge_);
  if (!std::isfinite(max_edge_) || max_edge_ <= 0.0)
    throw ParameterError("parameter 'max_edge' must be > 0, got " + std::to_string(max_edge_));
}

Polygon ConcaveHull::hull(const Points2& points) const {
  Polygon poly;
  poly.vertices = concaveHull(points, max_edge_);
  return poly;
}

}  // namespace depth_polygon_nav
