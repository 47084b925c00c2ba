// Vertex reduction after the hull (thesis 3.1.5, last paragraph): hullfit leaves many vertices along nearly
// straight runs; these functions remove them while keeping the polygon simple.
#pragma once

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/common/parameters.hpp"

namespace depth_polygon_nav {

struct SmoothingParams {
  /// A vertex closer than this to the previous kept vertex is dropped [m]; 0 disables.
  double min_vertex_distance = 0.01;
  /// A vertex whose distance from the line through its two neighbours is below this is dropped [m]; 0 disables.
  double collinear_tolerance = 0.005;
  /// Douglas-Peucker tolerance [m] applied after the two passes above; 0 disables.
  double douglas_peucker_tolerance = 0.0;

  /// Throws ParameterError naming the field for a negative or non-finite value.
  void validate() const;
  /// Reads "min_vertex_distance", "collinear_tolerance", "douglas_peucker_tolerance" (defaults above), validated.
  static SmoothingParams from(const ParameterSource& params);
};

/// Smooths one polygon (any orientation; the orientation is kept). The result is simple when the input is
/// simple: a removal that would make two edges cross is skipped (tested against the edges near the new one,
/// polygon/indexed_ring.hpp, with the decision of testing all). A polygon is never reduced below 3 vertices;
/// inputs with fewer than 3 vertices are returned unchanged. Removing vertices may leave some of the
/// cluster's points slightly outside (by at most the tolerances for the first two passes).
Points2 smoothPolygon(const Points2& vertices, const SmoothingParams& params);

}  // namespace depth_polygon_nav
