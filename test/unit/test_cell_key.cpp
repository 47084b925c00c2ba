// One key per grid cell (common/cell_key.hpp), as point thinning, the obstacle tracker and the world model
// use it: distinct cells never share a key, up to the edge of the range, and nothing beyond the range has one.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "depth_polygon_nav/common/cell_key.hpp"

using namespace depth_polygon_nav;

TEST(CellKey, DistinctCellsHaveDistinctKeysUpToTheEdgeOfTheRange) {
  const double edge = kMaxCellIndex - 1.0;
  std::set<uint64_t> keys;
  size_t cells = 0;
  for (const double i : {-edge, -edge + 1.0, -1.0, 0.0, 1.0, edge - 1.0, edge})
    for (const double j : {-edge, -edge + 1.0, -1.0, 0.0, 1.0, edge - 1.0, edge}) {
      const auto key = packCell(i, j);
      ASSERT_TRUE(key) << i << ", " << j;
      keys.insert(*key);
      ++cells;
    }
  EXPECT_EQ(keys.size(), cells);
  // The key says which cell it is: the same cell, the same key.
  EXPECT_EQ(packCell(3.0, -4.0), packCell(3.0, -4.0));
  EXPECT_NE(packCell(3.0, -4.0), packCell(-4.0, 3.0));
}

TEST(CellKey, NothingBeyondTheRangeOrNotANumberHasAKey) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const double bad : {kMaxCellIndex, -kMaxCellIndex, 1e300, inf, -inf, nan}) {
    EXPECT_FALSE(packCell(bad, 0.0)) << bad;
    EXPECT_FALSE(packCell(0.0, bad)) << bad;
  }
  // A point's cell: floor of its coordinates over the cell size, either side of zero.
  EXPECT_EQ(cellKey({0.01, 0.01}, 20.0), packCell(0.0, 0.0));
  EXPECT_EQ(cellKey({-0.01, 0.06}, 20.0), packCell(-1.0, 1.0));
  EXPECT_FALSE(cellKey({nan, 0.0}, 20.0));
  EXPECT_FALSE(cellKey({0.0, 1e300}, 20.0));
}
