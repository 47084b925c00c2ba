// The world model (thesis 3.1.6): FRA/AWR updates against hand-built view footprints, dedup, window,
// capacity, invalid input, and the world file round trip.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "depth_polygon_nav/common/parameters.hpp"
#include "depth_polygon_nav/world/world_model.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/io/world_file.hpp"

using namespace depth_polygon_nav;

namespace {

/// A camera at the origin looking along +x, +-0.5 rad, seeing the ground from 0.5 m to 3 m, except for the
/// bearings within +-0.1 rad where an obstacle at 1.5 m hides what lies behind it.
ViewFootprint footprintWithObstacle() {
  ViewFootprint f;
  f.apex = Point2(0, 0);
  f.centre_bearing = 0.0;
  for (int i = -10; i <= 10; ++i) {
    const double b = 0.05 * i;
    f.bearings.push_back(b);
    f.near.push_back(0.5);
    f.far.push_back(std::abs(b) <= 0.1 + 1e-9 ? 1.55 : 3.0);
  }
  return f;
}

std::set<std::pair<double, double>> asSet(const Points2& pts) {
  std::set<std::pair<double, double>> s;
  for (const auto& p : pts) s.emplace(p.x(), p.y());
  return s;
}

bool stores(const WorldModel& m, const Point2& p) { return asSet(m.points()).count({p.x(), p.y()}) > 0; }

WorldModelParams params(WorldUpdateMode mode, double resolution = 0.01) {
  WorldModelParams p;
  p.mode = mode;
  p.resolution = resolution;
  p.window_radius = 0.0;
  return p;
}

const Point2 kHidden(2.0, 0.0);     // behind the obstacle: not in view
const Point2 kInView(2.0, 0.6);     // bearing 0.29 rad, range 2.09 m: in view
const Point2 kObstacle(1.5, 0.02);  // the obstacle itself: in view
const Point2 kBeside(0.0, 2.0);     // bearing 90 deg: outside the field of view
const Point2 kBeyond(4.0, 0.5);     // beyond the far range
const Point2 kTooNear(0.3, 0.0);    // nearer than the near range

Points2 storedScene() { return {kHidden, kInView, kObstacle, kBeside, kBeyond, kTooNear}; }

}  // namespace

TEST(WorldModel, FraRemovesWhatIsInViewAndKeepsHiddenPoints) {
  WorldModel m(params(WorldUpdateMode::kFRA));
  m.update(storedScene(), ViewFootprint{}, Point2::Zero());
  ASSERT_EQ(m.size(), 6u);

  const Point2 fresh(1.51, -0.03);  // the obstacle seen again in the new frame
  const WorldUpdateStats s = m.update({fresh}, footprintWithObstacle(), Point2::Zero());
  EXPECT_EQ(s.removed_in_view, 2u);
  EXPECT_EQ(s.added, 1u);
  EXPECT_EQ(s.total, 5u);
  EXPECT_TRUE(stores(m, kHidden));
  EXPECT_TRUE(stores(m, kBeside));
  EXPECT_TRUE(stores(m, kBeyond));
  EXPECT_TRUE(stores(m, kTooNear));
  EXPECT_TRUE(stores(m, fresh));
  EXPECT_FALSE(stores(m, kInView));
  EXPECT_FALSE(stores(m, kObstacle));
}

TEST(WorldModel, NewSettingsKeepThePointsAndANewResolutionRebinsThem) {
  WorldModelParams p;
  p.mode = WorldUpdateMode::kAWR;
  p.resolution = 0.01;
  WorldModel model(p);
  Points2 row;  // 100 points 1 cm apart: one per 1 cm cell, two per 2 cm cell
  for (int i = 0; i < 100; ++i) row.emplace_back(0.005 + 0.01 * i, 0.5);
  model.update(row, ViewFootprint{}, Point2(0, 0));
  ASSERT_EQ(model.size(), 100u);

  p.mode = WorldUpdateMode::kFRA;
  p.window_radius = 0.1;  // applies at the next update, not now
  p.max_points = 10;
  uint64_t revision = model.revision();
  model.setParams(p);
  EXPECT_EQ(model.size(), 100u);
  EXPECT_EQ(model.revision(), revision);
  EXPECT_EQ(model.params().mode, WorldUpdateMode::kFRA);

  p.window_radius = 0.0;
  p.max_points = 1000;
  p.resolution = 0.02;
  model.setParams(p);
  EXPECT_EQ(model.size(), 50u);
  EXPECT_GT(model.revision(), revision);
  revision = model.revision();
  p.resolution = 0.0;  // dedup off: the 50 stay
  model.setParams(p);
  EXPECT_EQ(model.size(), 50u);

  WorldModelParams bad = p;
  bad.resolution = -1.0;
  EXPECT_THROW(model.setParams(bad), ParameterError);
  EXPECT_EQ(model.params().resolution, 0.0);
  EXPECT_EQ(model.size(), 50u);
}

TEST(WorldModel, AwrKeepsEveryPoint) {
  WorldModel m(params(WorldUpdateMode::kAWR));
  m.update(storedScene(), ViewFootprint{}, Point2::Zero());
  const WorldUpdateStats s = m.update({Point2(1.51, -0.03)}, footprintWithObstacle(), Point2::Zero());
  EXPECT_EQ(s.removed_in_view, 0u);
  EXPECT_EQ(s.total, 7u);
  for (const auto& p : storedScene()) EXPECT_TRUE(stores(m, p));
}

TEST(WorldModel, FraRemovesExactlyTheStoredPointsTheFootprintContains) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-6.0, 6.0), unit(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    ViewFootprint f;
    f.apex = Point2(coord(rng) / 3, coord(rng) / 3);
    f.centre_bearing = coord(rng);              // any direction, also past +-pi
    const double half = 0.2 + 2.0 * unit(rng);  // also views wider than a half-turn
    const int n = 2 + static_cast<int>(unit(rng) * 60);
    for (int i = 0; i < n; ++i) {
      f.bearings.push_back(-half + 2 * half * i / (n - 1));
      const double near = 0.3 + unit(rng);
      f.near.push_back(near);
      f.far.push_back(unit(rng) < 0.1 ? near - 0.1 : near + 4.0 * unit(rng));  // some columns see nothing
    }
    Points2 stored;
    for (int i = 0; i < 3000; ++i) stored.emplace_back(coord(rng), coord(rng));
    size_t expected_kept = 0;
    for (const auto& p : stored) expected_kept += f.contains(p) ? 0 : 1;

    WorldModel m(params(WorldUpdateMode::kFRA, 0.0));
    m.update(stored, ViewFootprint{}, Point2::Zero());
    const WorldUpdateStats s = m.update({}, f, Point2::Zero());
    EXPECT_EQ(s.total, expected_kept) << "trial " << trial;
    for (const auto& p : m.points()) EXPECT_FALSE(f.contains(p)) << "trial " << trial;
  }
}

TEST(WorldModel, MatchesAReferenceStoreOverRandomFramesWithDedupWindowAndRemoval) {
  // Reference: a map from grid cell to its first point, with the same remove-then-add order.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-3.0, 3.0), unit(0.0, 1.0);
  WorldModelParams p = params(WorldUpdateMode::kFRA, 0.05);
  p.window_radius = 2.5;
  WorldModel m(p);
  std::map<std::pair<long, long>, Point2> ref;
  auto cell = [&](const Point2& q) {
    return std::make_pair(static_cast<long>(std::floor(q.x() / 0.05)), static_cast<long>(std::floor(q.y() / 0.05)));
  };
  for (int frame = 0; frame < 60; ++frame) {
    const Point2 robot(coord(rng) / 6, coord(rng) / 6);
    ViewFootprint f = footprintWithObstacle();
    f.apex = robot;
    f.centre_bearing = 6.3 * unit(rng);
    Points2 pts;
    for (int i = 0; i < 400; ++i) {
      pts.emplace_back(coord(rng), coord(rng));
      if (i % 3 == 0) pts.push_back(pts.back() + Point2(0.001, 0.001));  // a neighbour, often in the same cell
    }
    for (auto it = ref.begin(); it != ref.end();)
      it = ((it->second - robot).norm() > p.window_radius || f.contains(it->second)) ? ref.erase(it) : std::next(it);
    for (const auto& q : pts)
      if ((q - robot).norm() <= p.window_radius) ref.emplace(cell(q), q);
    m.update(pts, f, robot);

    ASSERT_EQ(m.size(), ref.size()) << "frame " << frame;
    std::set<std::pair<double, double>> expected;
    for (const auto& [c, q] : ref) expected.emplace(q.x(), q.y());
    ASSERT_EQ(asSet(m.points()), expected) << "frame " << frame;
  }
}

TEST(WorldModel, FraWithoutFootprintRemovesNothing) {
  WorldModel m(params(WorldUpdateMode::kFRA));
  m.update(storedScene(), ViewFootprint{}, Point2::Zero());
  const WorldUpdateStats s = m.update({Point2(9, 9)}, ViewFootprint{}, Point2::Zero());
  EXPECT_EQ(s.removed_in_view, 0u);
  EXPECT_EQ(s.total, 7u);
}

TEST(WorldModel, DedupKeepsOnePointPerGridCell) {
  WorldModel m(params(WorldUpdateMode::kAWR, 0.02));
  const Points2 pts = {{0.001, 0.001}, {0.019, 0.019}, {0.021, 0.001}, {-0.001, 0.001}, {0.001, 0.001}};
  const WorldUpdateStats s = m.update(pts, ViewFootprint{}, Point2::Zero());
  EXPECT_EQ(s.added, 3u);  // cells (0,0), (1,0), (-1,0)
  EXPECT_EQ(s.deduplicated, 2u);
  EXPECT_TRUE(stores(m, pts[0]));  // the first point of a cell wins
  EXPECT_FALSE(stores(m, pts[1]));

  // A later frame into an occupied cell adds nothing.
  EXPECT_EQ(m.update({{0.01, 0.01}}, ViewFootprint{}, Point2::Zero()).deduplicated, 1u);

  WorldModel raw(params(WorldUpdateMode::kAWR, 0.0));
  EXPECT_EQ(raw.update(pts, ViewFootprint{}, Point2::Zero()).added, pts.size());
}

TEST(WorldModel, DedupCellFreedByFraTakesTheNewPoint) {
  WorldModel m(params(WorldUpdateMode::kFRA, 0.05));
  m.update({kInView}, ViewFootprint{}, Point2::Zero());
  const Point2 moved = kInView + Point2(0.01, 0.01);  // same 5 cm cell
  const WorldUpdateStats s = m.update({moved}, footprintWithObstacle(), Point2::Zero());
  EXPECT_EQ(s.removed_in_view, 1u);
  EXPECT_EQ(s.added, 1u);
  EXPECT_TRUE(stores(m, moved));
}

TEST(WorldModel, WindowDropsPointsFarFromTheRobot) {
  WorldModelParams p = params(WorldUpdateMode::kAWR);
  p.window_radius = 2.0;
  WorldModel m(p);
  WorldUpdateStats s = m.update({{1, 0}, {0, 1.9}, {2.5, 0}, {-3, 0}}, ViewFootprint{}, Point2::Zero());
  EXPECT_EQ(s.added, 2u);
  EXPECT_EQ(s.outside_window, 2u);

  s = m.update({{3.5, 0}}, ViewFootprint{}, Point2(2.0, 0.0));  // robot drove 2 m along x
  EXPECT_EQ(s.removed_outside_window, 1u);                      // (0, 1.9) is 2.76 m away now
  EXPECT_EQ(s.added, 1u);
  EXPECT_TRUE(stores(m, Point2(1, 0)));
  EXPECT_TRUE(stores(m, Point2(3.5, 0)));
  EXPECT_EQ(m.size(), 2u);
}

TEST(WorldModel, CapacityDropsTheFarthestPoints) {
  WorldModelParams p = params(WorldUpdateMode::kAWR);
  p.max_points = 3;
  WorldModel m(p);
  const WorldUpdateStats s = m.update({{5, 0}, {1, 0}, {0, 2}, {-4, 0}, {0, -3}}, ViewFootprint{}, Point2::Zero());
  EXPECT_EQ(s.removed_over_capacity, 2u);
  EXPECT_EQ(asSet(m.points()), asSet({{1, 0}, {0, 2}, {0, -3}}));
}

TEST(WorldModel, NonFinitePointsAreDropped) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  WorldModel m(params(WorldUpdateMode::kFRA));
  const WorldUpdateStats s = m.update({{nan, 1}, {1, nan}, {inf, 0}, {1, 1}}, ViewFootprint{}, Point2::Zero());
  EXPECT_EQ(s.invalid, 3u);
  EXPECT_EQ(s.added, 1u);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_TRUE(isFinite(m.points()[0]));
  // An unknown robot position switches the window off for that frame instead of dropping everything.
  WorldModelParams p = params(WorldUpdateMode::kAWR);
  p.window_radius = 1.0;
  WorldModel w(p);
  EXPECT_EQ(w.update({{0.5, 0}}, ViewFootprint{}, Point2(nan, 0)).added, 1u);
}

TEST(WorldModel, RevisionChangesOnlyWithThePoints) {
  WorldModel m(params(WorldUpdateMode::kFRA));
  const uint64_t r0 = m.revision();
  m.update({{1, 1}}, ViewFootprint{}, Point2::Zero());
  const uint64_t r1 = m.revision();
  EXPECT_GT(r1, r0);
  m.update({{1, 1}}, ViewFootprint{}, Point2::Zero());  // only a duplicate
  EXPECT_EQ(m.revision(), r1);
  m.clear();
  EXPECT_GT(m.revision(), r1);
  EXPECT_EQ(m.size(), 0u);
}

// Forgetting what moved: a walking person leaves no trail, what is only hidden stays.
TEST(WorldModel, AFreshlySeenFreeCellLosesItsPointAndAnOccludedOneStays) {
  WorldModelParams p = params(WorldUpdateMode::kFRA);
  p.decay_time = 0.5;
  WorldModel m(p);
  m.update({kInView, kHidden, kObstacle}, ViewFootprint{}, Point2(0, 0), 0.0);
  ASSERT_EQ(m.size(), 3u);
  // Within decay_time an unconfirmed point in view stays (a sensor flicker does not erase it)...
  m.update({kObstacle}, footprintWithObstacle(), Point2(0, 0), 0.3);
  EXPECT_TRUE(stores(m, kInView));
  // ...after it, the seen-free one goes; the obstacle, confirmed every frame, and the hidden point stay.
  const WorldUpdateStats s = m.update({kObstacle}, footprintWithObstacle(), Point2(0, 0), 0.6);
  EXPECT_EQ(s.removed_in_view, 1u);
  EXPECT_FALSE(stores(m, kInView));
  EXPECT_TRUE(stores(m, kObstacle));
  EXPECT_TRUE(stores(m, kHidden));
}

TEST(WorldModel, DecayTimeCountsOnlyInsideTheSensedArea) {
  WorldModelParams p = params(WorldUpdateMode::kFRA);
  p.decay_time = 0.2;
  WorldModel m(p);
  m.update({kInView, kBeside, kBeyond, kHidden}, ViewFootprint{}, Point2(0, 0), 0.0);
  // Long unconfirmed, but only kInView lies in sensed free space.
  m.update({}, footprintWithObstacle(), Point2(0, 0), 10.0);
  EXPECT_EQ(asSet(m.points()), asSet({kBeside, kBeyond, kHidden}));
  // Seen again in time keeps a point alive across many frames.
  m.update({kInView}, ViewFootprint{}, Point2(0, 0), 10.0);
  for (double t = 10.1; t < 12.0; t += 0.1) m.update({kInView}, footprintWithObstacle(), Point2(0, 0), t);
  EXPECT_TRUE(stores(m, kInView));
}

TEST(WorldModel, LaserBeamsFreeTheirCellsUpToTheHit) {
  WorldModelParams p = params(WorldUpdateMode::kFRA);
  WorldModel m(p);
  const Point2 on_beam(1.0, 0.0), at_hit(2.0, 0.0), behind_hit(2.5, 0.0), off_scan(-1.0, 0.0), no_echo(0.0, 3.0);
  m.update({on_beam, at_hit, behind_hit, off_scan, no_echo}, ViewFootprint{}, Point2(0, 0), 0.0);
  // 181 beams over +-90 deg, 2 m ahead; the beams near +90 deg get no echo, one beam is NaN.
  std::vector<float> ranges(181, 4.0f);
  for (size_t i = 80; i <= 100; ++i) ranges[i] = 2.0f;
  for (size_t i = 170; i < 181; ++i) ranges[i] = std::numeric_limits<float>::infinity();
  const double inc = M_PI / 180.0;
  const ViewFootprint free = laserFreeSpace(Point2(0, 0), 0.0, -M_PI / 2, inc, ranges, 0.1, 5.0, 0.05);
  EXPECT_NO_THROW(checkFootprint(free));
  EXPECT_EQ(m.forget(free, 1.0), 2u);  // on_beam and no_echo (free to range_max)
  EXPECT_EQ(asSet(m.points()), asSet({at_hit, behind_hit, off_scan}));

  // A clockwise scan (negative increment) frees the same space.
  WorldModel cw(p);
  cw.update({on_beam, at_hit}, ViewFootprint{}, Point2(0, 0), 0.0);
  std::vector<float> reversed(ranges.rbegin(), ranges.rend());
  EXPECT_EQ(cw.forget(laserFreeSpace(Point2(0, 0), 0.0, M_PI / 2, -inc, reversed, 0.1, 5.0, 0.05), 1.0), 1u);
  EXPECT_TRUE(stores(cw, at_hit));

  // NaN beams saw nothing; with decay_time a point the Kinect confirmed lately survives the laser.
  std::vector<float> unknown(181, std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(m.forget(laserFreeSpace(Point2(0, 0), 0.0, -M_PI / 2, inc, unknown, 0.1, 5.0, 0.05), 2.0), 0u);
  p.decay_time = 1.0;
  WorldModel decaying(p);
  decaying.update({on_beam}, ViewFootprint{}, Point2(0, 0), 0.0);
  EXPECT_EQ(decaying.forget(free, 0.5), 0u);
  EXPECT_EQ(decaying.forget(free, 1.5), 1u);
  EXPECT_THROW(laserFreeSpace(Point2(0, 0), 0.0, 0.0, 0.0, ranges, 0.1, 5.0, 0.05), InputError);
}

TEST(WorldModel, AMovingObstacleLeavesNoTrail) {
  // A 20 cm person walks across the view 2 m ahead, 1 cm per frame; the camera sees the ground to 3 m
  // except the bearings the person hides.
  WorldModelParams p = params(WorldUpdateMode::kFRA);
  p.decay_time = 0.1;
  WorldModel m(p);
  double t = 0.0;
  for (double y = -0.8; y <= 0.8; y += 0.01, t += 1.0 / 30.0) {
    Points2 person;
    for (double dy = 0.0; dy <= 0.2; dy += 0.01) person.emplace_back(2.0, y + dy);
    ViewFootprint f;
    for (int i = -50; i <= 50; ++i) {
      const double b = 0.01 * i;
      const double lo = std::atan2(y, 2.0), hi = std::atan2(y + 0.2, 2.0);
      f.bearings.push_back(b);
      f.near.push_back(0.5);
      f.far.push_back(b >= lo - 0.01 && b <= hi + 0.01 ? 2.05 : 3.0);
    }
    m.update(person, f, Point2(0, 0), t);
    for (const Point2& q : m.points())
      ASSERT_GE(q.y(), y - 0.1 - 1e-9) << "trail at y " << q.y() << " while the person is at " << y;
  }
}

TEST(WorldModel, ParametersAreValidated) {
  EXPECT_EQ(worldUpdateModeFromString("awr"), WorldUpdateMode::kAWR);
  EXPECT_EQ(worldUpdateModeFromString("FRA"), WorldUpdateMode::kFRA);
  EXPECT_THROW(worldUpdateModeFromString("fifo"), ParameterError);
  WorldModelParams p;
  p.resolution = -0.01;
  EXPECT_THROW(WorldModel{p}, ParameterError);
  p = {};
  p.window_radius = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(WorldModel{p}, ParameterError);
  p = {};
  p.max_points = 0;
  EXPECT_THROW(WorldModel{p}, ParameterError);
  p = {};
  p.decay_time = -1.0;
  try {
    WorldModel{p};
    ADD_FAILURE() << "a negative decay_time was accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("decay_time"), std::string::npos) << e.what();
  }
}

namespace {

class WorldFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("dpn_world_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path(name)) << text; }

  std::filesystem::path dir_;
};

}  // namespace

TEST_F(WorldFileTest, SaveLoadRoundTrip) {
  WorldModel m(params(WorldUpdateMode::kFRA));
  m.update(storedScene(), ViewFootprint{}, Point2::Zero());
  Polygons polys(1);
  polys[0].id = 4;
  polys[0].vertices = {{0, 0}, {1, 0}, {1, 1}};
  io::saveWorld(path("w.json"), m, polys, "map");

  WorldModel loaded(params(WorldUpdateMode::kFRA));
  const io::WorldFile f = io::loadWorld(path("w.json"), loaded);
  EXPECT_EQ(asSet(loaded.points()), asSet(m.points()));
  EXPECT_EQ(f.frame, "map");
  ASSERT_EQ(f.polygons.size(), 1u);
  EXPECT_EQ(f.polygons[0].id, 4);
  EXPECT_EQ(asSet(f.polygons[0].vertices), asSet(polys[0].vertices));
  // Atomic write: nothing but the file itself is left in the directory.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_), std::filesystem::directory_iterator()), 1);
}

TEST_F(WorldFileTest, FailedLoadLeavesTheModelUnchanged) {
  WorldModel m(params(WorldUpdateMode::kFRA));
  m.update(storedScene(), ViewFootprint{}, Point2::Zero());
  const auto before = asSet(m.points());
  const uint64_t revision = m.revision();

  write("garbage.json", "{\"format\": \"depth_polygon_nav/world\", \"version\": 1, \"points\": [[1, 2], ");
  write("wrong_format.json", "{\"points\": [[1, 2]], \"polygons\": []}");
  write("bad_point.json",
        "{\"format\": \"depth_polygon_nav/world\", \"version\": 1, \"points\": [[1, 2], [3, null]], "
        "\"polygons\": []}");
  write("no_polygons.json", "{\"format\": \"depth_polygon_nav/world\", \"version\": 1, \"points\": [[1, 2]]}");
  write("future.json", "{\"format\": \"depth_polygon_nav/world\", \"version\": 9, \"points\": [], \"polygons\": []}");
  for (const char* name :
       {"missing.json", "garbage.json", "wrong_format.json", "bad_point.json", "no_polygons.json", "future.json"}) {
    EXPECT_THROW(io::loadWorld(path(name), m), io::FileError) << name;
    EXPECT_EQ(asSet(m.points()), before) << name;
    EXPECT_EQ(m.revision(), revision) << name;
  }
}

TEST_F(WorldFileTest, FailedSaveKeepsThePreviousFile) {
  WorldModel m(params(WorldUpdateMode::kFRA));
  m.update({{1, 1}}, ViewFootprint{}, Point2::Zero());
  io::saveWorld(path("w.json"), m, {}, "world");
  EXPECT_THROW(io::saveWorld(path("no_such_dir/w.json"), m, {}, "world"), io::FileError);
  m.update({{2, 2}}, ViewFootprint{}, Point2::Zero());
  std::filesystem::create_directories(path("w.json.tmp." + std::to_string(::getpid())));  // blocks the temp
  EXPECT_THROW(io::saveWorld(path("w.json"), m, {}, "world"), io::FileError);
  EXPECT_EQ(io::readWorldFile(path("w.json")).points.size(), 1u);
}

TEST_F(WorldFileTest, FrameFilesCarryPointsFootprintAndRobot) {
  nlohmann::json j;
  j["frame"] = "world";
  j["points"] = io::pointsToJson({{1, 2}, {3, 4}});
  j["view_footprint"] = io::footprintToJson(footprintWithObstacle());
  io::writeJson(path("f0.json"), j);
  io::FrameFile f = io::readFrameFile(path("f0.json"));
  EXPECT_EQ(f.points.size(), 2u);
  EXPECT_EQ(f.footprint.bearings, footprintWithObstacle().bearings);
  EXPECT_EQ(f.footprint.far, footprintWithObstacle().far);
  EXPECT_EQ(f.robot, Point2(0, 0));  // the apex, when no robot is given
  EXPECT_TRUE(f.footprint.contains(kInView));
  EXPECT_FALSE(f.footprint.contains(kHidden));

  j["robot"] = {0.5, -1.0};
  j.erase("view_footprint");
  io::writeJson(path("f1.json"), j);
  f = io::readFrameFile(path("f1.json"));
  EXPECT_TRUE(f.footprint.empty());
  EXPECT_EQ(f.robot, Point2(0.5, -1.0));

  j.erase("robot");
  io::writeJson(path("f2.json"), j);
  EXPECT_FALSE(isFinite(io::readFrameFile(path("f2.json")).robot));  // no window for this frame
}

TEST_F(WorldFileTest, MalformedFootprintsAreRefusedByName) {
  const nlohmann::json good = io::footprintToJson(footprintWithObstacle());
  auto expectError = [&](nlohmann::json bad, const std::string& needle) {
    try {
      io::footprintFromJson(bad, "fp");
      ADD_FAILURE() << "accepted: " << bad.dump();
    } catch (const io::FileError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  nlohmann::json j = good;
  j["far"].erase(0);
  expectError(j, "differ in length");
  j = good;
  j["bearings"][3] = j["bearings"][2];
  expectError(j, "do not increase");
  j = good;
  j["near"][1] = "x";
  expectError(j, "near[1]");
  j = good;
  j.erase("apex");
  expectError(j, "apex");
  expectError(nlohmann::json::array(), "not an object");
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
