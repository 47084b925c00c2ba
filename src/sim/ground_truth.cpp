#include "depth_polygon_nav/sim/ground_truth.hpp"

#include <cmath>

namespace depth_polygon_nav::sim {

Points2 footprintOf(const Shape& s, int sides) {
  Points2 out;
  if (s.kind == Shape::Kind::kBox) {
    const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
    const double xs[4] = {-1, 1, 1, -1}, ys[4] = {-1, -1, 1, 1};
    for (int i = 0; i < 4; ++i) {
      const double x = xs[i] * s.half_x, y = ys[i] * s.half_y;
      out.emplace_back(s.center.x() + c * x - sn * y, s.center.y() + sn * x + c * y);
    }
    return out;
  }
  sides = std::max(sides, 3);
  const double r = s.radius / std::cos(3.14159265358979323846 / sides);
  for (int i = 0; i < sides; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / sides;
    out.emplace_back(s.center.x() + r * std::cos(a), s.center.y() + r * std::sin(a));
  }
  return out;
}

std::vector<Footprint> groundTruth(const Scene& scene, double t, const GroundTruthParams& params) {
  std::vector<Footprint> out;
  for (const Shape& s : scene.shapesAt(t)) {
    if (s.z_max <= params.h_min || s.z_min >= params.h_max) continue;
    Footprint f;
    f.object = s.object;
    f.name = scene.objects[static_cast<size_t>(s.object)].name;
    f.material = s.material;
    f.polygon.id = s.object;
    f.polygon.vertices = footprintOf(s, params.circle_sides);
    out.push_back(std::move(f));
  }
  return out;
}

namespace {
double segmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - p).norm();
}

bool inside(const Point2& p, const Points2& poly) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point2 &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}
}  // namespace

const Footprint* footprintHit(const Point2& centre, double radius, const std::vector<Footprint>& footprints) {
  for (const auto& f : footprints) {
    const Points2& v = f.polygon.vertices;
    if (v.size() < 3) continue;
    if (inside(centre, v)) return &f;
    for (size_t i = 0; i < v.size(); ++i)
      if (segmentDistance(centre, v[i], v[(i + 1) % v.size()]) < radius) return &f;
  }
  return nullptr;
}

bool discHitsFootprints(const Point2& centre, double radius, const std::vector<Footprint>& footprints) {
  return footprintHit(centre, radius, footprints) != nullptr;
}

}  // namespace depth_polygon_nav::sim
