#include "depth_polygon_nav/sim/synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace depth_polygon_nav {

namespace {
Polygon rectangle(double x0, double y0, double x1, double y1) {
  return Polygon{-1, {Point2(x0, y0), Point2(x1, y0), Point2(x1, y1), Point2(x0, y1)}};
}

Polygon circle(const Point2& c, double r, int sides) {
  Polygon p;
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * M_PI * k / sides;
    p.vertices.push_back(c + r * Point2(std::cos(a), std::sin(a)));
  }
  return p;
}

struct Segment2 {
  Point2 a, b;
};
}  // namespace

SyntheticScene makeSyntheticScene(const SyntheticSceneParams& params) {
  // One room in its own frame: 6 m x 5 m, origin at the lower-left inner corner.
  Polygons furniture{
      Polygon{-1,
              {Point2(0.3, 3.2), Point2(2.3, 3.2), Point2(2.3, 3.9), Point2(1.0, 3.9), Point2(1.0, 4.7),
               Point2(0.3, 4.7)}},         // L-shaped desk in the upper-left corner
      rectangle(4.2, 0.3, 5.7, 1.0),       // desk at the right wall
      rectangle(2.4, 1.6, 2.9, 2.1),       // chair
      rectangle(3.3, 2.5, 3.8, 3.0),       // chair behind it, a path between them
      rectangle(5.3, 2.6, 5.65, 3.8),      // bookcase
      circle(Point2(1.2, 0.8), 0.15, 16),  // bin
  };
  std::vector<Segment2> walls;
  if (params.walls) {
    walls = {{Point2(0, 0), Point2(6, 0)},
             {Point2(6, 0), Point2(6, 5)},
             {Point2(6, 5), Point2(3.9, 5)},
             {Point2(3.0, 5), Point2(0, 5)},
             {Point2(0, 5), Point2(0, 0)}};  // door gap 3.0..3.9 at the top
  }
  std::vector<Segment2> outline = walls;
  for (const auto& f : furniture)
    for (size_t i = 0; i < f.vertices.size(); ++i)
      outline.push_back({f.vertices[i], f.vertices[(i + 1) % f.vertices.size()]});
  std::vector<double> cumulative;
  double total = 0.0;
  for (const auto& s : outline) cumulative.push_back(total += (s.b - s.a).norm());

  SyntheticScene scene;
  std::mt19937 rng(params.seed);
  std::uniform_real_distribution<double> along(0.0, total);
  std::normal_distribution<double> noise(0.0, params.noise_sigma);
  for (int rx = 0; rx < params.rooms_x; ++rx) {
    for (int ry = 0; ry < params.rooms_y; ++ry) {
      const Point2 offset(6.5 * rx, 5.5 * ry);
      for (const auto& f : furniture) {
        Polygon moved = f;
        for (auto& v : moved.vertices) v += offset;
        moved.id = static_cast<int>(scene.furniture.size());
        scene.furniture.push_back(std::move(moved));
      }
      for (size_t k = 0; k < params.points_per_room; ++k) {
        const double s = along(rng);
        const size_t seg =
            static_cast<size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), s) - cumulative.begin());
        const Segment2& g = outline[std::min(seg, outline.size() - 1)];
        const double start = seg == 0 ? 0.0 : cumulative[seg - 1];
        const double len = (g.b - g.a).norm();
        const double t = len > 0.0 ? (s - start) / len : 0.0;
        scene.points.push_back(offset + g.a + t * (g.b - g.a) + Point2(noise(rng), noise(rng)));
      }
    }
  }
  return scene;
}

}  // namespace depth_polygon_nav
