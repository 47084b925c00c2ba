// A cell of a square grid as one 64-bit key, for the hash tables that keep one entry per cell (point thinning,
// the obstacle tracker's objects, the world model's dedup grid). Both cell indices stay within +-2^30 (2^30
// cells of 1 cm is 10,000 km) so that they pack side by side; the caller decides what a point beyond is.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

/// Cell indices i, j with |i|, |j| < kMaxCellIndex have a key.
constexpr double kMaxCellIndex = static_cast<double>(int64_t{1} << 30);

/// The key of cell (i, j), given as whole numbers (std::floor of a coordinate over the cell size); distinct
/// cells have distinct keys. nullopt when |i| or |j| is kMaxCellIndex or more, or not a number.
inline std::optional<uint64_t> packCell(double i, double j) {
  if (!(std::abs(i) < kMaxCellIndex && std::abs(j) < kMaxCellIndex)) return std::nullopt;
  constexpr int64_t kOffset = int64_t{1} << 30;  // makes both indices non-negative
  return static_cast<uint64_t>(static_cast<int64_t>(i) + kOffset) << 32 |
         static_cast<uint64_t>(static_cast<int64_t>(j) + kOffset);
}

/// The key of the cell holding `p` on a grid of `inv_cell` cells per metre; nullopt for a point that is not
/// finite or lies beyond the key's range.
inline std::optional<uint64_t> cellKey(const Point2& p, double inv_cell) {
  return packCell(std::floor(p.x() * inv_cell), std::floor(p.y() * inv_cell));
}

}  // namespace depth_polygon_nav
