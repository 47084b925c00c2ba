#include "depth_polygon_nav/sim/random_world.hpp"

#include <algorithm>
#include <cmath>

#include "depth_polygon_nav/planning/obstacle_field.hpp"

namespace depth_polygon_nav {

namespace {

Points2 convexShape(std::mt19937& rng, const Point2& c, double size, int n) {
  std::uniform_real_distribution<double> ang(0.0, 2.0 * M_PI), stretch(0.4, 1.0);
  std::vector<double> a(n);
  for (auto& x : a) x = ang(rng);
  std::sort(a.begin(), a.end());
  const double sx = size * stretch(rng), sy = size * stretch(rng), rot = ang(rng);
  Points2 out;
  for (double t : a) {
    const Point2 p(sx * std::cos(t), sy * std::sin(t));
    out.push_back(c +
                  Point2(std::cos(rot) * p.x() - std::sin(rot) * p.y(), std::sin(rot) * p.x() + std::cos(rot) * p.y()));
  }
  return out;
}

Points2 starShape(std::mt19937& rng, const Point2& c, double size, int n) {
  std::uniform_real_distribution<double> rad(0.25, 1.0), jitter(-0.3, 0.3);
  Points2 out;
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * M_PI * (k + 0.5 + jitter(rng)) / n;
    const double r = size * (k % 2 ? rad(rng) : 1.0);
    out.push_back(c + r * Point2(std::cos(t), std::sin(t)));
  }
  return out;
}

}  // namespace

PlanRequest randomWorld(const RandomWorldOptions& o, std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(0.0, o.extent), size(o.min_size, o.max_size), unit(0.0, 1.0);
  std::uniform_int_distribution<int> nv(3, std::max(3, o.max_vertices));
  PlanRequest req;
  req.radius = o.radius;
  req.safety_radius = o.safety_radius;
  for (int i = 0; i < o.polygons; ++i) {
    Polygon poly;
    poly.id = i;
    const double kind = unit(rng);
    Point2 c(pos(rng), pos(rng));
    if (o.messy && !req.polygons.empty() && unit(rng) < 0.2) {
      // Touch or overlap a previous polygon: start from one of its vertices.
      const auto& other = req.polygons[std::uniform_int_distribution<size_t>(0, req.polygons.size() - 1)(rng)];
      if (!other.vertices.empty())
        c = other.vertices[std::uniform_int_distribution<size_t>(0, other.vertices.size() - 1)(rng)];
    }
    const double s = size(rng);
    if (o.messy && kind < 0.07) {
      poly.vertices = {c};
    } else if (o.messy && kind < 0.15) {
      poly.vertices = {c, c + s * Point2(unit(rng) - 0.5, unit(rng) - 0.5) * 2.0};
    } else if (kind < 0.55) {
      poly.vertices = convexShape(rng, c + (unit(rng) < 0.5 ? Point2::Zero() : Point2(s, 0.0)), s, nv(rng));
    } else {
      poly.vertices = starShape(rng, c + Point2(s * 0.5, 0.0), s, 2 * ((nv(rng) + 1) / 2) + 2);
    }
    if (o.messy && poly.vertices.size() >= 3) {
      if (unit(rng) < 0.2) {  // collinear vertex in the middle of an edge
        const size_t k = std::uniform_int_distribution<size_t>(0, poly.vertices.size() - 1)(rng);
        const Point2 m = 0.5 * (poly.vertices[k] + poly.vertices[(k + 1) % poly.vertices.size()]);
        poly.vertices.insert(poly.vertices.begin() + static_cast<long>(k) + 1, m);
      }
      if (unit(rng) < 0.2) {  // duplicate vertex
        const size_t k = std::uniform_int_distribution<size_t>(0, poly.vertices.size() - 1)(rng);
        poly.vertices.insert(poly.vertices.begin() + static_cast<long>(k), poly.vertices[k]);
      }
    }
    if (unit(rng) < 0.5) std::reverse(poly.vertices.begin(), poly.vertices.end());
    req.polygons.push_back(std::move(poly));
  }
  const ObstacleField field(req.polygons, o.radius);
  const double lo = -0.1 * o.extent, hi = 1.1 * o.extent;
  std::uniform_real_distribution<double> end(lo, hi);
  auto draw = [&]() {
    Point2 p(end(rng), end(rng));
    for (int k = 0; k < o.endpoint_tries && !field.pointFree(p, o.radius); ++k) p = Point2(end(rng), end(rng));
    return p;
  };
  req.start = draw();
  req.goal = draw();
  return req;
}

}  // namespace depth_polygon_nav
