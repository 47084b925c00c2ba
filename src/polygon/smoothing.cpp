#include "depth_polygon_nav/polygon/smoothing.hpp"

#include <cmath>
#include <functional>
#include <string>
#include <vector>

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

// Repeatedly drops vertex i when drop(prev, i, next) holds and the new edge prev->next crosses nothing.
void dropVertices(Points2& ring, const std::function<bool(const Point2&, const Point2&, const Point2&)>& drop) {
  double area2 = signedArea2(ring);
  bool changed = true;
  while (changed && ring.size() > 3) {
    changed = false;
    for (size_t i = 0; i < ring.size() && ring.size() > 3;) {
      const size_t n = ring.size();
      const size_t prev = (i + n - 1) % n, next = (i + 1) % n;
      // Removing i takes the triangle (prev, i, next) off the area; the sign must stay (no folding over).
      const double after = area2 - cross(ring[prev], ring[i], ring[next]);
      if (drop(ring[prev], ring[i], ring[next]) && after != 0.0 && (after > 0) == (area2 > 0) &&
          !chordCrossesRing(ring, prev, next)) {
        ring.erase(ring.begin() + static_cast<long>(i));
        area2 = after;
        changed = true;
        continue;
      }
      ++i;
    }
  }
}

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
  Points2 ring = vertices;
  if (ring.size() < 4) return ring;
  const bool was_simple = isSimplePolygon(ring);
  if (params.min_vertex_distance > 0.0) {
    const double d2 = params.min_vertex_distance * params.min_vertex_distance;
    dropVertices(ring,
                 [d2](const Point2& prev, const Point2& v, const Point2&) { return (v - prev).squaredNorm() < d2; });
  }
  if (params.collinear_tolerance > 0.0) {
    const double tol = params.collinear_tolerance;
    dropVertices(ring, [tol](const Point2& prev, const Point2& v, const Point2& next) {
      return pointSegmentDistance(v, prev, next) < tol;
    });
  }
  if (params.douglas_peucker_tolerance > 0.0 && ring.size() > 3) {
    // Douglas-Peucker can make edges cross; retry with half the tolerance, then give up on this pass.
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
