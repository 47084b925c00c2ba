// The outer boundary of a CGAL alpha shape as a hull strategy (thesis 3.1.5).
#pragma once

#include "depth_polygon_nav/hull/hull_strategy.hpp"

namespace depth_polygon_nav {

/// Outer boundary of the regularized CGAL alpha shape with squared radius alpha_radius^2.
/// alpha_radius <= 0 picks the smallest alpha in the spectrum for which the shape is one solid component
/// bounded by a single simple loop; then every input point is inside or on the boundary. With an explicit
/// radius the shape may fall apart: the largest outer loop is returned and only the points of its
/// component are promised to be inside. No two-dimensional shape at all gives the convex hull.
Points2 alphaShapeHull(const Points2& points, double alpha_radius);

/// Plugin depth_polygon_nav/AlphaShape. Parameter: alpha_radius [m] (default 0 = automatic, see above).
class AlphaShape : public HullStrategy {
 public:
  Polygon hull(const Points2& points) const override;

 protected:
  void onInitialize(const ParameterSource& params) override;

 private:
  double alpha_radius_ = 0.0;
};

}  // namespace depth_polygon_nav
