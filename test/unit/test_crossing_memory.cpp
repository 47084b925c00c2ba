// Where people who crossed the robot's path walked: noted when walking across the path, not along it; one place
// per cell, the newest; forgotten after crossing_memory; bounded; settings validated by name.
#include <gtest/gtest.h>

#include <string>

#include "depth_polygon_nav/avoidance/crossing_memory.hpp"

using namespace depth_polygon_nav;

namespace {

MovingPoint walking(const Point2& at, const Point2& velocity) {
  MovingPoint m;
  m.position = at;
  m.velocity = velocity;
  return m;
}

const Point2 kAlongX(0.1, 0.0);  // a path along +x

bool holds(const CrossingMemory& memory, const Point2& p) {
  for (const Point2& q : memory.points())
    if ((q - p).norm() < 1e-12) return true;
  return false;
}

}  // namespace

TEST(CrossingMemory, RemembersWhoWalksAcrossThePathNotAlongIt) {
  CrossingMemory memory;
  memory.update({walking({1.0, 0.5}, {0.0, -1.0}),  // straight across
                 walking({2.0, 0.5}, {0.5, -0.6}),  // across at an angle: cos 0.64
                 walking({3.0, 0.0}, {-1.0, 0.1}),  // towards the robot along the path
                 walking({4.0, 0.0}, {0.9, 0.6})},  // ahead along it: cos 0.83
                kAlongX, 0.0);
  EXPECT_EQ(memory.points().size(), 2u);
  EXPECT_TRUE(holds(memory, {1.0, 0.5}));
  EXPECT_TRUE(holds(memory, {2.0, 0.5}));
  // A wider cone of "along" keeps the angled walker out too.
  CrossingMemoryParams narrow;
  narrow.along_path_cosine = 0.5;
  CrossingMemory strict(narrow);
  strict.update({walking({1.0, 0.5}, {0.0, -1.0}), walking({2.0, 0.5}, {0.5, -0.6})}, kAlongX, 0.0);
  EXPECT_EQ(strict.points().size(), 1u);
}

TEST(CrossingMemory, WithoutAPathNothingIsNotedButTheMemoryAges) {
  CrossingMemory memory;
  memory.update({walking({1.0, 0.5}, {0.0, -1.0})}, kAlongX, 0.0);
  memory.update({walking({1.0, -0.5}, {0.0, -1.0})}, Point2::Zero(), 1.0);
  EXPECT_EQ(memory.points().size(), 1u);
  EXPECT_TRUE(holds(memory, {1.0, 0.5}));
  memory.update({}, Point2::Zero(), 6.0 + 1e-6);
  EXPECT_TRUE(memory.empty());
}

TEST(CrossingMemory, ForgetsAfterTheMemoryAndWhenTheClockRunsBack) {
  CrossingMemoryParams params;
  params.memory = 2.0;
  CrossingMemory memory(params);
  memory.update({walking({1.0, 0.5}, {0.0, -1.0})}, kAlongX, 10.0);
  memory.update({walking({1.0, -0.5}, {0.0, -1.0})}, kAlongX, 11.0);
  memory.update({}, kAlongX, 12.0);  // 2 s: still remembered
  EXPECT_EQ(memory.points().size(), 2u);
  memory.update({}, kAlongX, 12.5);
  ASSERT_EQ(memory.points().size(), 1u);
  EXPECT_TRUE(holds(memory, {1.0, -0.5}));
  memory.update({}, kAlongX, 5.0);  // the clock jumped back: a place stamped in the future is forgotten
  EXPECT_TRUE(memory.empty());
}

TEST(CrossingMemory, OnePlacePerCellTheNewest) {
  CrossingMemory memory;  // 0.1 m cells
  memory.update({walking({1.01, 0.51}, {0.0, -1.0})}, kAlongX, 0.0);
  memory.update({walking({1.05, 0.55}, {0.0, -1.0})}, kAlongX, 5.0);
  ASSERT_EQ(memory.points().size(), 1u);
  EXPECT_TRUE(holds(memory, {1.05, 0.55}));
  memory.update({}, kAlongX, 10.5);  // refreshed at 5 s: kept 6 s from then
  EXPECT_EQ(memory.points().size(), 1u);
}

TEST(CrossingMemory, AFullMemoryRefreshesTheCellsItHas) {
  CrossingMemory memory;
  MovingPoints many;
  for (size_t i = 0; i < CrossingMemory::kMaxCells + 10; ++i)
    many.push_back(
        walking({0.1 * static_cast<double>(i % 100) + 0.05, 0.1 * static_cast<double>(i / 100) + 0.05}, {0.0, 1.0}));
  memory.update(many, kAlongX, 0.0);
  EXPECT_EQ(memory.points().size(), CrossingMemory::kMaxCells);
  // Later, one of the kept cells is walked again and a new one is not taken: at 6.5 s only the refreshed remains.
  memory.update({walking({0.05, 0.05}, {0.0, 1.0}), walking({-5.0, -5.0}, {0.0, 1.0})}, kAlongX, 1.0);
  memory.update({}, kAlongX, 6.5);
  ASSERT_EQ(memory.points().size(), 1u);
  EXPECT_TRUE(holds(memory, {0.05, 0.05}));
}

TEST(CrossingMemory, ANewCellSizeRegridsThePlacesKept) {
  CrossingMemory memory;
  memory.update({walking({1.01, 0.51}, {0.0, -1.0}), walking({1.15, 0.55}, {0.0, -1.0})}, kAlongX, 0.0);
  memory.update({walking({1.11, 0.59}, {0.0, -1.0})}, kAlongX, 1.0);  // the second cell, newer
  EXPECT_EQ(memory.points().size(), 2u);
  CrossingMemoryParams coarse;
  coarse.cell = 1.0;
  memory.setParams(coarse);
  ASSERT_EQ(memory.points().size(), 1u);
  EXPECT_TRUE(holds(memory, {1.11, 0.59}));  // the newest of the merged cell
  memory.update({}, kAlongX, 6.5);           // and its time kept
  EXPECT_EQ(memory.points().size(), 1u);
}

TEST(CrossingMemory, BadSettingsAreRefusedNamingThem) {
  auto refused = [](CrossingMemoryParams p, const std::string& name) {
    try {
      CrossingMemory memory(p);
      ADD_FAILURE() << name << " accepted";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    CrossingMemory memory;
    EXPECT_THROW(memory.setParams(p), ParameterError) << name;
    EXPECT_EQ(memory.params().cell, CrossingMemoryParams{}.cell);  // the old settings kept
  };
  CrossingMemoryParams p;
  p.cell = 0.0;
  refused(p, "crossing_cell");
  p = {};
  p.cell = std::nan("");
  refused(p, "crossing_cell");
  p = {};
  p.memory = -1.0;
  refused(p, "crossing_memory");
  p = {};
  p.along_path_cosine = 1.5;
  refused(p, "crossing_along_path_cosine");
  const MapParameterSource source({{"crossing_cell", "0.2"}, {"crossing_memory", "3"}});
  const CrossingMemoryParams read = CrossingMemoryParams::from(source);
  EXPECT_EQ(read.cell, 0.2);
  EXPECT_EQ(read.memory, 3.0);
  EXPECT_EQ(read.along_path_cosine, CrossingMemoryParams{}.along_path_cosine);
}
