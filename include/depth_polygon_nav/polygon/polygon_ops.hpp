// Predicates on polygons used by the hull and smoothing stages and by the tests: simplicity, containment,
// segment crossing. Polygons are vertex rings (closing edge implied), any orientation unless stated.
#pragma once

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

/// True when closed segments [a, b] and [c, d] share at least one point (touching counts).
bool segmentsIntersect(const Point2& a, const Point2& b, const Point2& c, const Point2& d);

/// Simple polygon: at least 3 vertices, no repeated vertex, no two non-adjacent edges touching, adjacent
/// edges meeting only at their shared vertex, and non-zero area. Each edge is tested against the edges near it
/// (indexed_ring.hpp): O(n log n) for rings whose edges are of similar length.
bool isSimplePolygon(const Points2& ring);

/// Whether the edge from ring[i] to ring[j] would cross or touch any edge of `ring` other than the edges
/// incident to i or j. O(n): the reference the indexed guard (IndexedRing::crosses) is tested against.
bool chordCrossesRing(const Points2& ring, size_t i, size_t j);
/// Whether the segment (a, b) touches any edge of `ring` except the edges with an end in `skip` (indices).
bool segmentCrossesRing(const Points2& ring, const Point2& a, const Point2& b, size_t skip1, size_t skip2,
                        size_t skip3 = static_cast<size_t>(-1));

/// Distance from p to the segment [a, b].
double pointSegmentDistance(const Point2& p, const Point2& a, const Point2& b);

/// Point in polygon (even-odd rule), counting points within `tolerance` of the boundary as inside.
bool containsPoint(const Points2& ring, const Point2& p, double tolerance = 1e-9);

/// Absolute area [m^2]; 0 for fewer than 3 vertices.
inline double polygonArea(const Points2& ring) { return 0.5 * std::abs(signedArea2(ring)); }

/// Reverses the ring in place if it is clockwise, so that signedArea2 >= 0.
void makeCounterClockwise(Points2& ring);

}  // namespace depth_polygon_nav
