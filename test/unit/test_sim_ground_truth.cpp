// The simulator's ground truth against its own renders: every rendered obstacle point in the height band
// lies in a ground-truth footprint of the object it belongs to, and footprints stay out of the band rules.
#include <gtest/gtest.h>

#include <cmath>

#include "depth_polygon_nav/sim/simulator.hpp"
#include "depth_polygon_nav/sim/ground_truth_json.hpp"
#include "depth_polygon_nav/sim/sim_yaml.hpp"

using namespace depth_polygon_nav;
using namespace depth_polygon_nav::sim;

namespace {
constexpr double kDeg = M_PI / 180.0;

double distanceToPolygon(const Point2& p, const Points2& v) {
  bool in = false;
  double best = 1e9;
  for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    const Point2 &a = v[i], &b = v[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
    const Point2 ab = b - a;
    const double u = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (a + u * ab - p).norm());
  }
  return in ? 0.0 : best;
}
}  // namespace

TEST(SimGroundTruth, RenderedObstaclePointsLieInTheirFootprints) {
  const Scene scene = io::loadScene("../config/scenes/thesis_room.yaml");
  GroundTruthParams band;
  const auto truth = groundTruth(scene, 0.0, band);
  SimulatorConfig cfg;
  Simulator sim(scene, cfg, Pose2{}, 0.0, 25 * kDeg);
  const CameraModel& cam = cfg.camera;
  size_t checked = 0, objects_seen = 0;
  std::vector<bool> seen(scene.objects.size(), false);
  for (double pan_deg : {90.0, 54.0, 18.0, -18.0, -54.0, -90.0}) {
    sim.ptu() = PanTiltModel(cfg.ptu, pan_deg * kDeg, 25 * kDeg);
    IdealDepth ideal;
    std::vector<uint16_t> mm;
    sim.renderDepth(mm, &ideal);
    const Shapes shapes = sim.shapesNow();
    const Eigen::Isometry3d pose = sim.worldToOptical();
    for (int v = 0; v < cam.height; v += 3)
      for (int u = 0; u < cam.width; u += 3) {
        const size_t i = static_cast<size_t>(v) * cam.width + u;
        if (ideal.label[i] < 0) continue;
        const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
        const Eigen::Vector3d p = pose * (ray * ideal.depth[i]);
        if (p.z() <= band.h_min || p.z() >= band.h_max) continue;
        const int object = shapes[static_cast<size_t>(ideal.label[i])].object;
        double d = 1e9;
        for (const auto& f : truth)
          if (f.object == object) d = std::min(d, distanceToPolygon(p.head<2>(), f.polygon.vertices));
        EXPECT_LT(d, 1e-3) << scene.objects[object].name << " at " << p.transpose();
        seen[static_cast<size_t>(object)] = true;
        ++checked;
      }
  }
  for (bool s : seen) objects_seen += s;
  EXPECT_GT(checked, 10000u);
  EXPECT_GE(objects_seen, 10u);  // walls, chairs, desks, monitors, bookcase, coat
}

TEST(SimGroundTruth, BandSelectsParts) {
  const Scene scene = io::loadScene("../config/scenes/thesis_room.yaml");
  GroundTruthParams band;
  auto names = [&](const GroundTruthParams& b) {
    std::set<std::string> n;
    for (const auto& f : groundTruth(scene, 0.0, b)) n.insert(f.name);
    return n;
  };
  const auto all = names(band);
  EXPECT_TRUE(all.count("coat"));
  EXPECT_TRUE(all.count("left_monitor"));
  EXPECT_FALSE(all.count("door_lintel"));  // 2.0-2.5 m: above the robot
  band.h_min = 0.2;
  band.h_max = 0.4;  // a laser-like slice: the coat and the monitors drop out, chair legs stay
  const auto slice = names(band);
  EXPECT_FALSE(slice.count("coat"));
  EXPECT_FALSE(slice.count("left_monitor"));
  EXPECT_TRUE(slice.count("near_chair"));
  const auto j = io::groundTruthToJson(scene, 0.0, GroundTruthParams{});
  EXPECT_EQ(j.at("scene"), "thesis_room");
  const Polygons back = io::polygonsFromJson(j);
  EXPECT_EQ(back.size(), groundTruth(scene, 0.0, GroundTruthParams{}).size());
  for (const auto& p : back) EXPECT_GT(signedArea2(p.vertices), 0.0);  // counter-clockwise
}

TEST(SimGroundTruth, DiscCollision) {
  Footprint f;
  f.polygon.vertices = footprintOf(Shape::box({2, 0}, 1, 1, 0, 1));
  EXPECT_TRUE(discHitsFootprints({1.3, 0}, 0.25, {f}));
  EXPECT_FALSE(discHitsFootprints({1.2, 0}, 0.25, {f}));
  EXPECT_TRUE(discHitsFootprints({2, 0}, 0.1, {f}));  // inside
}

TEST(SimGroundTruth, SnapshotsFollowMovingObstacles) {
  const Scene scene = io::loadScene("../config/scenes/dynamic.yaml");
  const auto j = io::groundTruthToJson(scene, 0.0, GroundTruthParams{}, {0.0, 1.0, 2.0});
  ASSERT_EQ(j.at("snapshots").size(), 3u);
  auto personY = [&](size_t k) {
    for (const auto& p : j.at("snapshots")[k].at("polygons"))
      if (p.at("name") == "crossing_person") return io::pointsFromJson(p.at("vertices")).front().y();
    return std::nan("");
  };
  // 0.9 m/s from y = 2 towards y = -2.
  EXPECT_NEAR(personY(0) - personY(1), 0.9, 1e-9);
  EXPECT_NEAR(personY(1) - personY(2), 0.9, 1e-9);
  // A static scene has no snapshots even when asked.
  EXPECT_FALSE(io::groundTruthToJson(io::loadScene("../config/scenes/corridor.yaml"), 0.0, GroundTruthParams{}, {1.0})
                   .contains("snapshots"));
}
