// Benchmark input: the world points after the thesis's start-up sweep of the thesis room (config/scenes),
// as the world model holds them. Six simulated depth frames (Kinect error model: disparity noise and 11-bit
// quantisation, so walls seen at 3 m are centimetres thick and ragged; projector shadows), projected with the
// thesis's 0.5-3.5 m range and 0.05-1.5 m band, accumulated by the FRA world model at 1 cm, then rounded to
// float as world_points carries them. One room gives 23,969 points (the thesis reports 23,940 after its sweep);
// `rooms` copies side by side, one sweep each, give that many times more.
#pragma once

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/sim/sim_yaml.hpp"
#include "depth_polygon_nav/sim/simulator.hpp"
#include "depth_polygon_nav/world/world_model.hpp"

namespace depth_polygon_nav::bench {

inline const sim::Scene& thesisRoom() {
  static const sim::Scene s = io::loadScene(std::string(DPN_SOURCE_DIR) + "/config/scenes/thesis_room.yaml");
  return s;
}

// The world points after one start-up sweep in each of `rooms` copies of the thesis room, 5 m apart in y.
inline Points2 sweptRooms(int rooms) {
  sim::Scene scene;
  scene.name = "thesis_rooms";
  for (int r = 0; r < rooms; ++r)
    for (sim::SceneObject o : thesisRoom().objects) {
      o.position.y() += 5.0 * r;
      o.name += "_" + std::to_string(r);
      scene.objects.push_back(o);
    }
  WorldModelParams wp;  // FRA at 1 cm as the world model nodelet runs; no window, so every room stays
  wp.window_radius = 0.0;
  wp.max_points = 1000000;
  WorldModel world(wp);
  const sim::SimulatorConfig config;
  const DepthProjector projector(config.camera);
  std::vector<uint16_t> mm;
  ProjectionResult frame;
  uint64_t seed = 1;
  for (int r = 0; r < rooms; ++r) {
    const sim::Pose2 pose{0.0, 5.0 * r, 0.0};
    for (double pan_deg : {90.0, 54.0, 18.0, -18.0, -54.0, -90.0}) {  // config/scripts/thesis_sweep.yaml
      sim::SimulatorConfig c = config;
      c.seed = seed++;
      sim::Simulator simulator(scene, c, pose, pan_deg * M_PI / 180, 25 * M_PI / 180);
      simulator.renderDepth(mm);
      DepthView view;
      view.width = c.camera.width;
      view.height = c.camera.height;
      view.data = mm.data();
      view.step = static_cast<size_t>(view.width) * sizeof(uint16_t);
      projector.project(view, simulator.worldToOptical(), frame);
      world.update(frame.points, frame.footprint, Point2(pose.x, pose.y));
    }
  }
  Points2 out;
  out.reserve(world.size());
  for (const auto& p : world.points())
    out.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));  // sensor_msgs/PointCloud2 float32
  return out;
}

inline const Points2& kinectPoints(int rooms) {
  static std::map<int, Points2> cache;
  auto it = cache.find(rooms);
  if (it == cache.end()) it = cache.emplace(rooms, sweptRooms(rooms)).first;
  return it->second;
}

}  // namespace depth_polygon_nav::bench
