// Scene and script files, object motion, robot and head kinematics, the sensor schedule.
#include <gtest/gtest.h>

#include <cmath>

#include "depth_polygon_nav/sim/simulator.hpp"
#include "depth_polygon_nav/sim/sim_yaml.hpp"

using namespace depth_polygon_nav;
using namespace depth_polygon_nav::sim;

namespace {
constexpr double kDeg = M_PI / 180.0;

std::string errorOf(const std::string& yaml) {
  try {
    io::sceneFromYamlText(yaml, "test.yaml");
  } catch (const io::FileError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(SimScene, ShippedScenesAndScriptsLoad) {
  for (const std::string name : {"thesis_room", "corridor", "laser_blind", "dynamic"}) {
    const Scene s = io::loadScene("../config/scenes/" + name + ".yaml");
    EXPECT_EQ(s.name, name);
    EXPECT_GT(s.objects.size(), 4u);
  }
  for (const std::string name : {"thesis_sweep", "corridor_drive", "laser_blind_approach", "dynamic_crossing"}) {
    const Script s = io::loadScript("../config/scripts/" + name + ".yaml");
    EXPECT_EQ(s.name, name);
    EXPECT_GT(s.duration(), 5.0);
  }
  EXPECT_TRUE(io::loadScene("../config/scenes/dynamic.yaml").hasMovingObjects());
  EXPECT_FALSE(io::loadScene("../config/scenes/thesis_room.yaml").hasMovingObjects());
}

TEST(SimScene, CompositeTypesBecomeParts) {
  const Scene s = io::sceneFromYamlText(R"(
name: t
objects:
  - {type: table, name: desk, center: [2, 1], size: [1.2, 0.6], height: 0.75, yaw_deg: 90}
  - {type: chair, name: c, center: [0, 0]}
  - {type: shelf, name: b, center: [0, 3], size: [0.4, 0.9, 1.8], boards: 4}
  - {type: wall, name: w, from: [0, -2], to: [4, -2], thickness: 0.2, height: 2}
  - {type: hanging, name: coat, center: [1, 1], size: [0.3, 0.5], z_min: 0.6, z_max: 1.6, material: dark}
)");
  ASSERT_EQ(s.objects.size(), 5u);
  EXPECT_EQ(s.objects[0].parts.size(), 5u);  // top + 4 legs
  EXPECT_EQ(s.objects[1].parts.size(), 6u);  // seat + 4 legs + back
  EXPECT_EQ(s.objects[2].parts.size(), 7u);  // back + 2 sides + 4 boards
  const Shapes w = s.shapesAt(0);
  // The desk turned 90 deg: its top's long side lies along world y.
  EXPECT_NEAR(w[0].center.x(), 2.0, 1e-12);
  EXPECT_NEAR(std::abs(std::sin(w[0].yaw)), 1.0, 1e-12);
  EXPECT_NEAR(w[0].z_max, 0.75, 1e-12);
  // The wall: centred between its ends, 4 m long.
  const Shape& wall = w[w.size() - 2];
  EXPECT_NEAR(wall.center.x(), 2.0, 1e-12);
  EXPECT_NEAR(wall.half_x, 2.0, 1e-12);
  EXPECT_EQ(w.back().material, Material::kDark);
  EXPECT_NEAR(w.back().z_min, 0.6, 1e-12);
}

TEST(SimScene, BadFilesNameTheProblem) {
  EXPECT_NE(errorOf("objects: [{type: sofa, center: [0, 0]}]").find("unknown type 'sofa'"), std::string::npos);
  EXPECT_NE(errorOf("objects: [{type: box, name: b1, center: [0, 0], size: [1, 1]}]").find("object 'b1'"),
            std::string::npos);
  EXPECT_NE(
      errorOf("objects: [{type: box, center: [0, 0], size: [1, 1, 1], colour: red}]").find("unknown key 'colour'"),
      std::string::npos);
  EXPECT_NE(errorOf("objects: [{type: box, center: [0, 0], size: [1, 1, 1], material: glass}]").find("glass"),
            std::string::npos);
  EXPECT_NE(errorOf("objects: [{type: box, center: [0, 0], size: [1, -1, 1]}]").find("not positive"),
            std::string::npos);
  EXPECT_NE(errorOf("objects: {a: 1}").find("'objects' must be a list"), std::string::npos);
  EXPECT_NE(errorOf("objects: [").find("not valid YAML"), std::string::npos);
  EXPECT_THROW(io::loadScene("no/such/scene.yaml"), io::FileError);
  EXPECT_THROW(io::scriptFromYamlText("segments: [{duration: 0}]"), io::FileError);
  EXPECT_THROW(io::scriptFromYamlText("segments: [{duration: 1, vy: 0.2}]"), io::FileError);  // differential
  EXPECT_THROW(io::scriptFromYamlText("drive: tank\nsegments: [{duration: 1}]"), io::FileError);
}

TEST(SimScene, MotionModes) {
  Motion m;
  m.waypoints = {{0, 0}, {2, 0}};
  m.speed = 1.0;
  m.start_time = 1.0;
  EXPECT_NEAR(m.positionAt(0.5).x(), 0.0, 1e-12);  // waits before its start
  EXPECT_NEAR(m.positionAt(2.5).x(), 1.5, 1e-12);
  EXPECT_NEAR(m.positionAt(4.5).x(), 0.5, 1e-12);  // back_and_forth: on the way back
  m.mode = Motion::Mode::kOnce;
  EXPECT_NEAR(m.positionAt(10).x(), 2.0, 1e-12);
  m.mode = Motion::Mode::kLoop;
  m.waypoints = {{0, 0}, {1, 0}, {1, 1}};  // closing leg back to (0, 0) is sqrt(2)
  EXPECT_NEAR(m.positionAt(1.0 + 2.0 + std::sqrt(2.0) + 0.5).x(), 0.5, 1e-9);
  const Scene dyn = io::loadScene("../config/scenes/dynamic.yaml");
  EXPECT_GT((dyn.shapesAt(0)[4].center - dyn.shapesAt(1.0)[4].center).norm(), 0.8);
}

TEST(SimScene, DifferentialAndHolonomicKinematics) {
  RobotParams p;
  RobotModel diff(p);
  diff.setCommand({0.5, 0.3, M_PI / 4});  // vy is dropped for a differential base
  EXPECT_EQ(diff.command().vy, 0.0);
  for (int i = 0; i < 400; ++i) diff.step(0.01);  // a quarter... an eighth of 8 s circle: 4 s * 45 deg/s = 180 deg
  const double r = 0.5 / (M_PI / 4);
  EXPECT_NEAR(diff.pose().x, 0.0, 1e-9);
  EXPECT_NEAR(diff.pose().y, 2 * r, 1e-9);
  EXPECT_NEAR(std::abs(diff.pose().yaw), M_PI, 1e-9);
  p.drive = DriveMode::kHolonomic;
  RobotModel holo(p);
  holo.setCommand({0.0, 0.4, 0.0});
  holo.step(2.0);
  EXPECT_NEAR(holo.pose().y, 0.8, 1e-12);
  holo.setCommand({5.0, 0, 0});  // clamped
  EXPECT_NEAR(holo.command().vx, p.max_linear, 1e-12);
}

TEST(SimScene, HeadMovesAtItsSpeedAndSettles) {
  PanTiltParams p;
  PanTiltModel head(p, 0.0, 0.0);
  head.setTarget(1.0, 10.0);  // tilt clamped to its limit
  head.step(0.5);
  EXPECT_NEAR(head.pan(), 0.5, 1e-12);
  EXPECT_NEAR(head.panVelocity(), 1.0, 1e-12);
  head.step(1.0);
  EXPECT_TRUE(head.settled());
  EXPECT_NEAR(head.tilt(), p.tilt_max, 1e-12);
}

TEST(SimScene, ThesisSweepTakesSixSettledFramesLeftToRight) {
  const Script script = io::loadScript("../config/scripts/thesis_sweep.yaml");
  const Scene scene = io::loadScene("../config/scenes/thesis_room.yaml");
  Simulator sim(scene, SimulatorConfig{}, script.start, script.start_pan, script.start_tilt);
  SensorSchedule schedule = scriptSchedule(script);
  std::vector<double> pans;
  std::vector<double> poses, sensors;
  while (!schedule.empty()) {
    const SensorEvent e = schedule.pop();
    runScript(script, sim, e.time);
    if (e.stream == Stream::kPose) {
      poses.push_back(e.time);
      EXPECT_FALSE(sim.inCollision()) << "at t=" << e.time;
    } else {
      sensors.push_back(e.time);
    }
    if (e.stream == Stream::kDepth && e.time < 6.0) {
      EXPECT_TRUE(sim.ptu().settled());
      EXPECT_NEAR(sim.ptu().tilt(), 25 * kDeg, 1e-9);
      pans.push_back(sim.ptu().pan());
    }
  }
  ASSERT_EQ(pans.size(), 6u);
  for (size_t i = 0; i < 6; ++i) EXPECT_NEAR(pans[i], (90.0 - 36.0 * i) * kDeg, 1e-9);
  // Every sensor stamp lies strictly between two pose stamps.
  ASSERT_FALSE(poses.empty());
  for (double t : sensors) {
    EXPECT_GT(t, poses.front());
    EXPECT_LT(t, poses.back());
    for (double p : poses) EXPECT_GT(std::abs(t - p), 1e-4);
  }
  // The run drives towards the door between the chairs.
  EXPECT_GT(sim.robot().pose().x, 1.5);
}

TEST(SimScene, ScheduleIsTimeOrdered) {
  SensorSchedule s;
  s.addPeriodic(Stream::kPose, 20, 0.0, 0.0, 1.0);
  s.addPeriodic(Stream::kScan, 10, 0.013, 0.0, 1.0);
  s.addAt(Stream::kDepth, 0.5);
  double last = -1;
  int n = 0;
  while (!s.empty()) {
    const SensorEvent e = s.pop();
    EXPECT_GE(e.time, last);
    last = e.time;
    ++n;
  }
  EXPECT_EQ(n, 20 + 10 + 1);
}

TEST(SimScene, StopAtObstaclesActsAsABumper) {
  Scene scene;
  scene.objects = {SceneObject::single("wall", {2.05, 0}, Shape::box({0, 0}, 0.1, 4, 0, 2))};
  SimulatorConfig cfg;
  cfg.stop_at_obstacles = true;
  Simulator sim(scene, cfg);
  sim.robot().setCommand({0.5, 0, 0});
  EXPECT_FALSE(sim.advanceTo(6.0));  // would reach x = 3 through the wall
  EXPECT_FALSE(sim.inCollision());
  EXPECT_NEAR(sim.robot().pose().x, 2.0 - cfg.robot.radius, 0.5 * 0.01 + 1e-9);  // within one step
  EXPECT_EQ(sim.robot().command().vx, 0.0);
  cfg.stop_at_obstacles = false;
  Simulator ghost(scene, cfg);
  ghost.robot().setCommand({0.5, 0, 0});
  EXPECT_TRUE(ghost.advanceTo(4.0));
  EXPECT_TRUE(ghost.inCollision());  // x = 2: inside the wall
}
