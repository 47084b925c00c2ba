#include "depth_polygon_nav/avoidance/point_thinning.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

namespace {
uint64_t mix(uint64_t k) {  // splitmix64's finaliser: neighbouring cells land far apart
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  return k ^ (k >> 31);
}
}  // namespace

PointThinning::PointThinning(double cell) {
  if (!(cell > 0.0) || !std::isfinite(cell))
    throw ParameterError("point thinning: cell must be > 0 m and finite, got " + std::to_string(cell));
  inv_cell_ = 1.0 / cell;
}

Points2 PointThinning::thin(const Points2& points) {
  Points2 kept;
  for (const size_t i : keep(points)) kept.push_back(points[i]);
  return kept;
}

std::vector<size_t> PointThinning::keep(const Points2& points) {
  std::vector<size_t> kept;
  size_t capacity = 16;
  while (capacity < 2 * points.size()) capacity *= 2;  // at most half full: short probe runs
  // Grown to the largest frame so far; given back after a much larger one, so one huge frame is not kept.
  if (table_.size() < capacity || table_.size() > 4 * capacity) {
    table_.assign(capacity, 0);
    table_.shrink_to_fit();
  }
  std::fill(table_.begin(), table_.begin() + static_cast<std::ptrdiff_t>(capacity), 0);
  const uint64_t mask = capacity - 1;
  for (size_t i = 0; i < points.size(); ++i) {
    const Point2& p = points[i];
    if (!isFinite(p)) continue;
    const std::optional<uint64_t> cell = cellKey(p, inv_cell_);
    if (!cell) {
      kept.push_back(i);  // too far to share a cell with anything the robot meets; kept as it is
      continue;
    }
    const uint64_t key = *cell + 1;  // 0 marks an empty slot
    for (uint64_t slot = mix(key) & mask;; slot = (slot + 1) & mask) {
      if (table_[slot] == key) break;
      if (table_[slot] == 0) {
        table_[slot] = key;
        kept.push_back(i);
        break;
      }
    }
  }
  return kept;
}

}  // namespace depth_polygon_nav
