// Area agreement between two sets of polygons (our obstacles against ground-truth footprints), as
// intersection over union of the regions the two sets cover. Overlapping polygons within a set count once.
#pragma once

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

struct AreaScore {
  double predicted_area = 0.0;     ///< [m^2] area covered by the predicted set
  double truth_area = 0.0;         ///< [m^2] area covered by the truth set
  double intersection_area = 0.0;  ///< [m^2]
  double union_area = 0.0;         ///< [m^2]
  /// intersection / union; 1 when both sets are empty (nothing predicted, nothing there).
  double iou = 1.0;
};

/// Scanline integration: rows `row_spacing` apart (midpoint rule in y), exact interval lengths in x, so the
/// error is O(row_spacing^2) per edge. Polygons with fewer than 3 vertices have no area. Each polygon is read
/// with the even-odd rule, in either orientation. Throws InputError for row_spacing <= 0.
AreaScore scoreAreas(const Polygons& predicted, const Polygons& truth, double row_spacing = 0.005);

}  // namespace depth_polygon_nav
