// The rooms-and-furniture world generator: deterministic by seed, the size asked for, start and goal free
// in different rooms and joined through the doors (the tangent planner's path passes the PathChecker).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "depth_polygon_nav/planning/obstacle_field.hpp"
#include "depth_polygon_nav/planning/path_checker.hpp"
#include "depth_polygon_nav/planning/tangent_visibility_planner.hpp"
#include "depth_polygon_nav/sim/rooms_world.hpp"

using namespace depth_polygon_nav;

namespace {

PlanRequest rooms(const RoomsWorldOptions& o, unsigned seed) {
  std::mt19937 rng(seed);
  return roomsWorld(o, rng);
}

TEST(RoomsWorld, SameSeedSameWorldOtherSeedOtherWorld) {
  RoomsWorldOptions o;
  const PlanRequest a = rooms(o, 4), b = rooms(o, 4), c = rooms(o, 5);
  ASSERT_EQ(a.polygons.size(), b.polygons.size());
  for (size_t k = 0; k < a.polygons.size(); ++k) EXPECT_EQ(a.polygons[k].vertices, b.polygons[k].vertices) << k;
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_FALSE(a.polygons.size() == c.polygons.size() && a.start == c.start);
}

TEST(RoomsWorld, StartAndGoalFreeInDifferentRoomsAndJoined) {
  const auto planner = std::make_unique<TangentVisibilityPlanner>();
  planner->initialize("planner", MapParameterSource(std::map<std::string, std::string>{{"incremental", "false"}}));
  int legs = 0, seats = 0;
  for (unsigned seed = 0; seed < 12; ++seed) {
    RoomsWorldOptions o;
    o.rooms_x = 2 + static_cast<int>(seed % 3);
    o.rooms_y = 1 + static_cast<int>(seed % 2);
    PlanRequest req = rooms(o, seed);
    const ObstacleField field(req.polygons, req.radius);
    EXPECT_TRUE(field.pointFree(req.start, req.radius)) << seed;
    EXPECT_TRUE(field.pointFree(req.goal, req.radius)) << seed;
    const auto room = [&](const Point2& p) {
      return std::make_pair(static_cast<int>(p.x() / o.room_size), static_cast<int>(p.y() / o.room_size));
    };
    EXPECT_EQ(room(req.start), std::make_pair(0, 0)) << seed;
    EXPECT_EQ(room(req.goal), std::make_pair(o.rooms_x - 1, o.rooms_y - 1)) << seed;
    for (const auto& p : req.polygons) {
      ASSERT_EQ(p.vertices.size(), 4u);
      const double a = (p.vertices[1] - p.vertices[0]).norm(), b = (p.vertices[3] - p.vertices[0]).norm();
      legs += a < 0.06 && std::abs(a - b) < 1e-9;
      seats += a > 0.39 && a < 0.47 && std::abs(a - b) < 1e-9;
    }
    req.time_budget = 30.0;
    const PlanResult res = planner->plan(req);
    ASSERT_EQ(res.status, PlanStatus::kOk) << seed << ": " << res.message;
    const auto rep = PathChecker(req.polygons).check(res.path, req.start, req.goal, req.radius);
    EXPECT_TRUE(rep.valid) << seed << ": " << rep.problem;
  }
  EXPECT_GT(legs, 0);  // both kinds of chairs and tables occur
  EXPECT_GT(seats, 0);
}

TEST(RoomsWorld, SizedByVertexCount) {
  for (size_t n : {1000u, 4000u, 10000u}) {
    const RoomsWorldOptions o = roomsWorldOptionsFor(n);
    const size_t got = vertexCount(rooms(o, static_cast<unsigned>(n)).polygons);
    EXPECT_GT(got, 0.7 * n) << n;
    EXPECT_LT(got, 1.3 * n) << n;
  }
}

TEST(RoomsWorld, BadOptionsAreRefusedByName) {
  std::mt19937 rng(1);
  RoomsWorldOptions o;
  o.rooms_x = 0;
  EXPECT_THROW(roomsWorld(o, rng), std::invalid_argument);
  o = RoomsWorldOptions();
  o.room_size = 1.0;
  try {
    roomsWorld(o, rng);
    FAIL() << "a room smaller than its corridor was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("room_size"), std::string::npos);
  }
  o = RoomsWorldOptions();
  o.door_width = 0.3;
  EXPECT_THROW(roomsWorld(o, rng), std::invalid_argument);
}

}  // namespace
