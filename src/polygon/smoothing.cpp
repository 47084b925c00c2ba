#include "depth_polygon_nav/polygon/smoothing.hpp"

#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "depth_polygon_nav/polygon/indexed_ring.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"

namespace depth_polygon_nav {

void SmoothingParams::validate() const {
  auto check = [](const char* name, double v) {
    if (!std::isfinite(v) || v < 0.0)
      throw ParameterError(std::string("parameter '") + name + "' must be a finite value >= 0, got " +
                           std::to_string(v));
  };
  check("min_vertex_distance", min_vertex_distance);
  check("collinear_tolerance", collinear_tolerance);
  check("douglas_peucker_tolerance", douglas_peucker_tolerance);
}

SmoothingParams SmoothingParams::from(const ParameterSource& params) {
  SmoothingParams s;
  s.min_vertex_distance = params.get("min_vertex_distance", s.min_vertex_distance);
  s.collinear_tolerance = params.get("collinear_tolerance", s.collinear_tolerance);
  s.douglas_peucker_tolerance = params.get("douglas_peucker_tolerance", s.douglas_peucker_tolerance);
  s.validate();
  return s;
}

namespace {

// The ring being smoothed: ids into the input vertices, linked, with its edges indexed for the guard.
class Reduction {
 public:
  explicit Reduction(const Points2& vertices) : vertices_(vertices) {
    std::vector<uint32_t> ids(vertices.size());
    std::iota(ids.begin(), ids.end(), 0u);
    ring_.reset(vertices, ids, ringLayout(vertices));
  }

  /// Sweeps the ring from its first vertex, dropping vertex v when drop(prev, v, next) holds, the area keeps
  /// its sign and the new edge prev -> next touches no other edge; repeats until a sweep drops nothing. Never
  /// below 3 vertices. The arithmetic is that of erasing from a vector in ring order, so results match it bit
  /// for bit.
  template <class Drop>
  void dropVertices(Drop&& drop) {
    double area2 = signedArea2(points());
    bool changed = true;
    while (changed && ring_.size() > 3) {
      changed = false;
      for (uint32_t v = first_; ring_.size() > 3;) {
        const uint32_t p = ring_.prev(v), n = ring_.next(v);
        const bool last = n == first_;
        const double after = area2 - cross(vertices_[p], vertices_[v], vertices_[n]);
        if (drop(vertices_[p], vertices_[v], vertices_[n]) && after != 0.0 && (after > 0) == (area2 > 0) &&
            !ring_.crosses(vertices_[p], vertices_[n], p, n)) {
          ring_.erase(v);
          if (v == first_) first_ = n;
          area2 = after;
          changed = true;
        }
        if (last) break;
        v = n;
      }
    }
  }

  /// The remaining vertices in ring order.
  Points2 points() const { return ring_.vertices(first_); }

 private:
  const Points2& vertices_;
  IndexedRing ring_;
  uint32_t first_ = 0;
};

void douglasPeucker(const Points2& ring, size_t from, size_t to, double tol, std::vector<bool>& keep) {
  // Chain from..to (indices modulo n, to > from in unwrapped numbering).
  const size_t n = ring.size();
  double worst = -1.0;
  size_t worst_k = from;
  for (size_t k = from + 1; k < to; ++k) {
    const double d = pointSegmentDistance(ring[k % n], ring[from % n], ring[to % n]);
    if (d > worst) {
      worst = d;
      worst_k = k;
    }
  }
  if (worst > tol) {
    keep[worst_k % n] = true;
    douglasPeucker(ring, from, worst_k, tol, keep);
    douglasPeucker(ring, worst_k, to, tol, keep);
  }
}

Points2 douglasPeuckerRing(const Points2& ring, double tol) {
  const size_t n = ring.size();
  size_t far = 0;
  for (size_t k = 1; k < n; ++k)
    if ((ring[k] - ring[0]).squaredNorm() > (ring[far] - ring[0]).squaredNorm()) far = k;
  std::vector<bool> keep(n, false);
  keep[0] = keep[far] = true;
  douglasPeucker(ring, 0, far, tol, keep);
  douglasPeucker(ring, far, n, tol, keep);
  Points2 out;
  for (size_t k = 0; k < n; ++k)
    if (keep[k]) out.push_back(ring[k]);
  return out;
}

}  // namespace

Points2 smoothPolygon(const Points2& vertices, const SmoothingParams& params) {
  if (vertices.size() < 4) return vertices;
  Reduction reduction(vertices);
  if (params.min_vertex_distance > 0.0) {
    const double d2 = params.min_vertex_distance * params.min_vertex_distance;
    reduction.dropVertices(
        [d2](const Point2& prev, const Point2& v, const Point2&) { return (v - prev).squaredNorm() < d2; });
  }
  if (params.collinear_tolerance > 0.0) {
    const double tol = params.collinear_tolerance;
    reduction.dropVertices([tol](const Point2& prev, const Point2& v, const Point2& next) {
      return pointSegmentDistance(v, prev, next) < tol;
    });
  }
  Points2 ring = reduction.points();
  if (params.douglas_peucker_tolerance > 0.0 && ring.size() > 3) {
    // Douglas-Peucker can make edges cross; retry with half the tolerance, then give up on this pass.
    const bool was_simple = isSimplePolygon(vertices);
    double tol = params.douglas_peucker_tolerance;
    for (int attempt = 0; attempt < 6; ++attempt, tol *= 0.5) {
      Points2 reduced = douglasPeuckerRing(ring, tol);
      if (reduced.size() >= 3 && (!was_simple || isSimplePolygon(reduced)) &&
          (signedArea2(reduced) > 0) == (signedArea2(ring) > 0)) {
        ring.swap(reduced);
        break;
      }
    }
  }
  return ring;
}

}  // namespace depth_polygon_nav
