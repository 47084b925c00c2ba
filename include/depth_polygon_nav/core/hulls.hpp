// Hull strategies (thesis 3.1.5). Every one returns a simple counter-clockwise polygon whose vertices are
// input points, or, for fewer than 3 distinct points or collinear input, the 1 or 2 extreme points.
// Non-finite and duplicate input points are ignored.
#pragma once

#include "depth_polygon_nav/strategies/hull_strategy.hpp"

namespace depth_polygon_nav {

/// Convex hull (CGAL::convex_hull_2), counter-clockwise, without collinear boundary points. Contains every
/// input point.
Points2 convexHull(const Points2& points);

/// The convex hull with the input points that lie exactly on its edges inserted as vertices (in order).
Points2 convexHullWithBoundaryPoints(const Points2& points);

/// The thesis's hullfit (after P. Wasmeier): start from the convex hull in clockwise order (with the points on its edges as vertices, so a
/// replacement never lands on the boundary); while an edge
/// a->b is longer than max_edge, replace it by a->c->b with c the data point not yet on the hull that has
/// the smallest non-negative clockwise angle from a->b at a and lies closer to a than |ab|. An edge with no
/// such point, or whose replacement would touch another edge, stays. Returned counter-clockwise.
/// Promise: simple, and every input point inside or on the boundary (the triangle a-c-b cut away holds no
/// point, since any point in it would have a smaller angle than c).
/// Limitation (of the method): a cluster that encloses free space, such as all four walls of a room seen as
/// one cluster, keeps that space inside, because no point across the opening is nearer than the edge is long;
/// AlphaShape with an explicit alpha_radius gives such a cluster its thin outline instead.
Points2 concaveHull(const Points2& points, double max_edge);

/// Outer boundary of the regularized CGAL alpha shape with squared radius alpha_radius^2.
/// alpha_radius <= 0 picks the smallest alpha in the spectrum for which the shape is one solid component
/// bounded by a single simple loop; then every input point is inside or on the boundary. With an explicit
/// radius the shape may fall apart: the largest outer loop is returned and only the points of its
/// component are promised to be inside. No two-dimensional shape at all gives the convex hull.
Points2 alphaShapeHull(const Points2& points, double alpha_radius);

/// Plugin depth_polygon_nav/ConvexHull. No parameters.
class ConvexHullStrategy : public HullStrategy {
 public:
  Polygon hull(const Points2& points) const override;

 protected:
  void onInitialize(const ParameterSource&) override {}
};

/// Plugin depth_polygon_nav/ConcaveHull. Parameter: max_edge [m] (default 0.1).
class ConcaveHullStrategy : public HullStrategy {
 public:
  Polygon hull(const Points2& points) const override;

 protected:
  void onInitialize(const ParameterSource& params) override;

 private:
  double max_edge_ = 0.1;
};

/// Plugin depth_polygon_nav/AlphaShape. Parameter: alpha_radius [m] (default 0 = automatic, see above).
class AlphaShapeStrategy : public HullStrategy {
 public:
  Polygon hull(const Points2& points) const override;

 protected:
  void onInitialize(const ParameterSource& params) override;

 private:
  double alpha_radius_ = 0.0;
};

/// Finite points without duplicates, in first-appearance order (helper shared by the hulls).
Points2 distinctFinitePoints(const Points2& points);

}  // namespace depth_polygon_nav
