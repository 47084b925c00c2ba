// The Avoidance nodelet's thinning of a depth frame: one real point per cell, none lost beyond a cell.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "depth_polygon_nav/avoidance/point_thinning.hpp"
#include "depth_polygon_nav/common/errors.hpp"

using namespace depth_polygon_nav;

TEST(PointThinning, KeepsOneInputPointPerCellAndEveryDroppedOneLiesWithinACell) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Points2 in;
  for (int i = 0; i < 50000; ++i) in.emplace_back(u(rng), u(rng) * 0.1);
  PointThinning thinning(0.02);
  const Points2 out = thinning.thin(in);
  EXPECT_LT(out.size(), in.size() / 5);
  EXPECT_GT(out.size(), 1500u);  // the 4 m x 0.4 m strip has 4000 cells, most of them hit
  // Brute force: every kept point is an input point, no two share a cell, every input point shares a cell with a
  // kept one.
  const auto cell = [](const Point2& p) { return std::make_pair(std::floor(p.x() / 0.02), std::floor(p.y() / 0.02)); };
  std::map<std::pair<double, double>, Point2> kept;
  for (const Point2& p : out) EXPECT_TRUE(kept.emplace(cell(p), p).second);
  for (const Point2& p : in) {
    const auto it = kept.find(cell(p));
    ASSERT_NE(it, kept.end());
    EXPECT_LE((it->second - p).norm(), 0.02 * std::sqrt(2.0) + 1e-12);
  }
  // The first point of a cell is the one kept, and a second call with the same table answers the same.
  EXPECT_EQ(out.front(), in.front());
  EXPECT_EQ(thinning.thin(in), out);
}

TEST(PointThinning, SkipsNonFinitePointsAndKeepsFarOnesAsTheyAre) {
  PointThinning thinning(0.05);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Points2 out = thinning.thin({{nan, 0.0}, {0.01, 0.01}, {0.02, 0.02}, {1e300, 0.0}, {1e300, 0.0}, {0.0, -0.01}});
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[0], Point2(0.01, 0.01));
  EXPECT_EQ(out[1], Point2(1e300, 0.0));
  EXPECT_EQ(out[3], Point2(0.0, -0.01));  // another cell: y < 0
  EXPECT_TRUE(thinning.thin({}).empty());
  // keep() names the same points by index.
  EXPECT_EQ(thinning.keep({{nan, 0.0}, {0.01, 0.01}, {0.02, 0.02}, {1e300, 0.0}, {1e300, 0.0}, {0.0, -0.01}}),
            (std::vector<size_t>{1, 3, 4, 5}));
  EXPECT_FALSE(cellKey({nan, 0.0}, 20.0));
  EXPECT_EQ(cellKey({0.01, 0.01}, 20.0), cellKey({0.04, 0.0}, 20.0));
  EXPECT_NE(cellKey({0.01, 0.01}, 20.0), cellKey({0.01, -0.01}, 20.0));
}

TEST(PointThinning, RefusesACellThatIsNotPositive) {
  EXPECT_THROW(PointThinning(0.0), ParameterError);
  EXPECT_THROW(PointThinning(std::numeric_limits<double>::quiet_NaN()), ParameterError);
}
