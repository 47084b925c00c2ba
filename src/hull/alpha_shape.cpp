// CGAL alpha shapes, kept in their own translation unit (heavy templates).
#include <CGAL/Alpha_shape_2.h>
#include <CGAL/Alpha_shape_face_base_2.h>
#include <CGAL/Alpha_shape_vertex_base_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "depth_polygon_nav/hull/alpha_shape.hpp"
#include "depth_polygon_nav/hull/convex_hull.hpp"

namespace depth_polygon_nav {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Alpha_shape_vertex_base_2<K>;
using Fb = CGAL::Alpha_shape_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Triangulation = CGAL::Delaunay_triangulation_2<K, Tds>;
using CgalAlphaShape = CGAL::Alpha_shape_2<Triangulation>;
using Vertex = CgalAlphaShape::Vertex_handle;

Point2 toPoint(const Vertex& v) { return Point2(v->point().x(), v->point().y()); }

// Clockwise angle in (0, 2 pi] from direction `from` to direction `to`.
double clockwiseAngle(const Point2& from, const Point2& to) {
  double a = std::atan2(from.x() * to.y() - from.y() * to.x(), from.dot(to));  // counter-clockwise
  a = -a;
  if (a <= 0.0) a += 2.0 * M_PI;
  return a;
}

// Cuts a closed walk that passes a vertex more than once into loops that each pass it once.
void splitAtRepeats(const std::vector<Vertex>& walk, std::vector<Points2>& loops) {
  std::vector<Vertex> stack;
  std::map<Vertex, size_t> position;
  auto emit = [&](size_t from) {
    Points2 loop;
    for (size_t k = from; k < stack.size(); ++k) {
      loop.push_back(toPoint(stack[k]));
      position.erase(stack[k]);
    }
    stack.resize(from);
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  };
  for (const Vertex& v : walk) {
    auto it = position.find(v);
    if (it != position.end()) emit(it->second);
    position[v] = stack.size();
    stack.push_back(v);
  }
  emit(0);
}

// The regular edges of the shape chained into loops with the interior on the left (outer boundaries come out
// counter-clockwise, holes clockwise). Where the boundary pinches at a vertex, the walk takes the outgoing
// edge nearest clockwise to the incoming one, so it never crosses itself; the walk is then cut at the
// vertices it passes twice, so every loop is simple.
std::vector<Points2> boundaryLoops(const CgalAlphaShape& shape) {
  std::map<Vertex, std::vector<Vertex>> out;
  for (auto e = shape.alpha_shape_edges_begin(); e != shape.alpha_shape_edges_end(); ++e) {
    const auto face = e->first;
    const int i = e->second;
    Vertex u = face->vertex(CgalAlphaShape::ccw(i)), v = face->vertex(CgalAlphaShape::cw(i));
    if (shape.classify(face) != CgalAlphaShape::INTERIOR) std::swap(u, v);
    out[u].push_back(v);
  }
  std::vector<Points2> loops;
  for (auto& [start, targets] : out) {
    while (!targets.empty()) {
      std::vector<Vertex> walk{start};
      Vertex prev = start, cur = targets.back();
      targets.pop_back();
      while (cur != start) {
        walk.push_back(cur);
        auto& next = out[cur];
        if (next.empty()) break;  // not closed (cannot happen for a regularized shape); dropped below
        const Point2 back = toPoint(prev) - toPoint(cur);
        size_t pick = 0;
        for (size_t k = 1; k < next.size(); ++k)
          if (clockwiseAngle(back, toPoint(next[k]) - toPoint(cur)) <
              clockwiseAngle(back, toPoint(next[pick]) - toPoint(cur)))
            pick = k;
        prev = cur;
        cur = next[pick];
        next.erase(next.begin() + static_cast<long>(pick));
      }
      if (cur == start) splitAtRepeats(walk, loops);
    }
  }
  return loops;
}

// Outer loops (positive area), largest first.
std::vector<Points2> outerLoops(const CgalAlphaShape& shape) {
  std::vector<Points2> outer;
  for (auto& loop : boundaryLoops(shape))
    if (signedArea2(loop) > 0.0) outer.push_back(std::move(loop));
  std::sort(outer.begin(), outer.end(),
            [](const Points2& a, const Points2& b) { return signedArea2(a) > signedArea2(b); });
  return outer;
}
}  // namespace

Points2 alphaShapeHull(const Points2& input, double alpha_radius) {
  const Points2 points = distinctFinitePoints(input);
  Points2 convex = convexHull(points);
  if (convex.size() < 3) return convex;
  std::vector<K::Point_2> pts;
  pts.reserve(points.size());
  for (const auto& p : points) pts.emplace_back(p.x(), p.y());
  CgalAlphaShape shape(pts.begin(), pts.end(), 0.0, CgalAlphaShape::REGULARIZED);

  if (alpha_radius > 0.0) {
    shape.set_alpha(alpha_radius * alpha_radius);
    auto outer = outerLoops(shape);
    return outer.empty() ? convex : outer.front();
  }
  // Automatic: walk up the alpha spectrum from CGAL's optimum for one component until the outline is one
  // simple loop (a pinch at a vertex would otherwise split it); the convex hull ends the walk.
  constexpr int kMaxSteps = 64;
  auto alpha = shape.find_optimal_alpha(1);
  for (int step = 0; alpha != shape.alpha_end() && step < kMaxSteps; ++alpha, ++step) {
    shape.set_alpha(*alpha);
    auto outer = outerLoops(shape);
    if (outer.size() == 1) return outer.front();
  }
  return convex;
}

void AlphaShape::onInitialize(const ParameterSource& params) {
  alpha_radius_ = params.get("alpha_radius", alpha_radius_);
  if (!std::isfinite(alpha_radius_) || alpha_radius_ < 0.0)
    throw ParameterError("parameter 'alpha_radius' must be >= 0 (0 = automatic), got " + std::to_string(alpha_radius_));
}

Polygon AlphaShape::hull(const Points2& points) const {
  Polygon poly;
  poly.vertices = alphaShapeHull(points, alpha_radius_);
  return poly;
}

}  // namespace depth_polygon_nav
