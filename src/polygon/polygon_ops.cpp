#include "depth_polygon_nav/polygon/polygon_ops.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "depth_polygon_nav/polygon/indexed_ring.hpp"

namespace depth_polygon_nav {

namespace {
int orientationSign(const Point2& a, const Point2& b, const Point2& c) {
  const double v = cross(a, b, c);
  return (v > 0) - (v < 0);
}
// c lies within the bounding box of [a, b] (used only when a, b, c are collinear).
bool onSegmentBox(const Point2& a, const Point2& b, const Point2& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
         c.y() <= std::max(a.y(), b.y());
}
}  // namespace

bool segmentsIntersect(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  // Bounding boxes first: most pairs in a ring are far apart.
  if (std::max(a.x(), b.x()) < std::min(c.x(), d.x()) || std::max(c.x(), d.x()) < std::min(a.x(), b.x()) ||
      std::max(a.y(), b.y()) < std::min(c.y(), d.y()) || std::max(c.y(), d.y()) < std::min(a.y(), b.y()))
    return false;
  const int o1 = orientationSign(a, b, c), o2 = orientationSign(a, b, d);
  const int o3 = orientationSign(c, d, a), o4 = orientationSign(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  if (o1 == 0 && onSegmentBox(a, b, c)) return true;
  if (o2 == 0 && onSegmentBox(a, b, d)) return true;
  if (o3 == 0 && onSegmentBox(c, d, a)) return true;
  if (o4 == 0 && onSegmentBox(c, d, b)) return true;
  return false;
}

bool isSimplePolygon(const Points2& ring) {
  const size_t n = ring.size();
  if (n < 3 || signedArea2(ring) == 0.0) return false;
  std::vector<uint32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 0u);
  std::vector<uint32_t> by_xy = ids;
  std::sort(by_xy.begin(), by_xy.end(), [&](uint32_t a, uint32_t b) {
    return ring[a].x() < ring[b].x() || (ring[a].x() == ring[b].x() && ring[a].y() < ring[b].y());
  });
  for (size_t k = 1; k < n; ++k)
    if (ring[by_xy[k]] == ring[by_xy[k - 1]]) return false;
  // Adjacent edges share one vertex; they must not overlap (fold back along each other).
  for (size_t i = 0; i < n; ++i) {
    const Point2& shared = ring[(i + 1) % n];
    const Point2& p = ring[i];
    const Point2& q = ring[(i + 2) % n];
    if (cross(shared, p, q) == 0.0 && (p - shared).dot(q - shared) > 0.0) return false;
  }
  // No two non-adjacent edges may touch.
  IndexedRing index;
  index.reset(ring, ids, ringLayout(ring));
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t j = static_cast<uint32_t>((i + 1) % n);
    if (index.crosses(ring[i], ring[j], i, j)) return false;
  }
  return true;
}

bool segmentCrossesRing(const Points2& ring, const Point2& a, const Point2& b, size_t skip1, size_t skip2,
                        size_t skip3) {
  const size_t n = ring.size();
  for (size_t k = 0; k < n; ++k) {
    const size_t k2 = (k + 1) % n;
    auto skipped = [&](size_t v) { return v == skip1 || v == skip2 || v == skip3; };
    if (skipped(k) || skipped(k2)) continue;
    if (segmentsIntersect(a, b, ring[k], ring[k2])) return true;
  }
  return false;
}

bool chordCrossesRing(const Points2& ring, size_t i, size_t j) {
  return segmentCrossesRing(ring, ring[i], ring[j], i, j);
}

double pointSegmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 == 0.0) return (p - a).norm();
  const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

bool containsPoint(const Points2& ring, const Point2& p, double tolerance) {
  const size_t n = ring.size();
  if (n == 0) return false;
  bool inside = false;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2& a = ring[i];
    const Point2& b = ring[j];
    if (pointSegmentDistance(p, a, b) <= tolerance) return true;
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

void makeCounterClockwise(Points2& ring) {
  if (signedArea2(ring) < 0.0) std::reverse(ring.begin(), ring.end());
}

}  // namespace depth_polygon_nav
