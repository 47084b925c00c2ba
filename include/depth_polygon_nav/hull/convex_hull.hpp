// Convex hulls (CGAL) and the point cleaning every hull strategy starts from (thesis 3.1.5).
// Non-finite and duplicate input points are ignored.
#pragma once

#include "depth_polygon_nav/hull/hull_strategy.hpp"

namespace depth_polygon_nav {

/// Finite points without duplicates, in first-appearance order (helper shared by the hulls).
Points2 distinctFinitePoints(const Points2& points);

/// Convex hull (CGAL::convex_hull_2), counter-clockwise, without collinear boundary points. Contains every
/// input point.
Points2 convexHull(const Points2& points);

/// The convex hull with the input points that lie exactly on its edges inserted as vertices (in order).
Points2 convexHullWithBoundaryPoints(const Points2& points);

/// Plugin depth_polygon_nav/ConvexHull. No parameters.
class ConvexHull : public HullStrategy {
 public:
  Polygon hull(const Points2& points) const override;

 protected:
  void onInitialize(const ParameterSource&) override {}
};

}  // namespace depth_polygon_nav
