// The thesis's concave hull (hullfit, 3.1.5): the convex hull carved in along long edges.
#pragma once

#include "depth_polygon_nav/hull/hull_strategy.hpp"

namespace depth_polygon_nav {

/// The thesis's hullfit (after P. Wasmeier): start from the convex hull in clockwise order (with the points on its
/// edges as vertices, so a replacement never lands on the boundary); while an edge a->b is longer than max_edge,
/// replace it by a->c->b with c the data point not yet on the hull that has the smallest non-negative clockwise angle
/// from a->b at a and lies closer to a than |ab|. An edge with no such point, or whose replacement would touch another
/// edge, stays. Returned counter-clockwise. Promise: simple, and every input point inside or on the boundary (the
/// triangle a-c-b cut away holds no point, since any point in it would have a smaller angle than c). Limitation (of the
/// method): a cluster that encloses free space, such as all four walls of a room seen as one cluster, keeps that space
/// inside, because no point across the opening is nearer than the edge is long; AlphaShape with an explicit
/// alpha_radius gives such a cluster its thin outline instead.
/// Cost: the points sit on a uniform grid (hull/point_grid.hpp); a step scans only the cells of a thin wedge
/// along the edge, widened until it provably holds the best point, and tests the two new edges against the ring
/// edges in the cells they cross (polygon/indexed_ring.hpp), so it grows with the edge's length, not with the
/// cluster. The result is that of scanning every point and every ring edge at each step.
Points2 concaveHull(const Points2& points, double max_edge);

/// Plugin depth_polygon_nav/ConcaveHull. Parameter: max_edge [m] (default 0.1).
class ConcaveHull : public HullStrategy {
 public:
  Polygon hull(const Points2& points) const override;

 protected:
  void onInitialize(const ParameterSource& params) override;

 private:
  double max_edge_ = 0.1;
};

}  // namespace depth_polygon_nav
