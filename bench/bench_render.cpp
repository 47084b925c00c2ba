// One simulated Kinect frame of the thesis room (640x480): ray casting with per-shape screen bounds
// ("ours") against testing every shape at every pixel ("bruteforce"), and the full frame with the error model.
#include <benchmark/benchmark.h>

#include <cmath>

#include "depth_polygon_nav/sim/simulator.hpp"
#include "depth_polygon_nav/sim/sim_yaml.hpp"

using namespace depth_polygon_nav;
using namespace depth_polygon_nav::sim;

namespace {
const Scene& room() {
  static const Scene s = io::loadScene(std::string(DPN_SOURCE_DIR) + "/config/scenes/thesis_room.yaml");
  return s;
}

Eigen::Isometry3d sweepPose() {
  // Looking at the left desk and the near chair (the second frame of the thesis sweep).
  return RobotGeometry().opticalInFootprint(54 * M_PI / 180, 25 * M_PI / 180);
}

void renderIdeal(benchmark::State& state, bool culling) {
  DepthRenderer r(CameraModel::kinect());
  r.setCulling(culling);
  const Shapes shapes = room().shapesAt(0);
  IdealDepth out;
  for (auto _ : state) {
    r.render(shapes, sweepPose(), out);
    benchmark::DoNotOptimize(out.depth.data());
  }
  state.counters["shapes"] = static_cast<double>(shapes.size());
}

void BM_IdealOurs(benchmark::State& state) { renderIdeal(state, true); }
void BM_IdealBrute(benchmark::State& state) { renderIdeal(state, false); }

void BM_KinectFrameOurs(benchmark::State& state) {
  Simulator sim(room(), SimulatorConfig{}, Pose2{}, 54 * M_PI / 180, 25 * M_PI / 180);
  std::vector<uint16_t> mm;
  for (auto _ : state) {
    sim.renderDepth(mm);
    benchmark::DoNotOptimize(mm.data());
  }
}
}  // namespace

BENCHMARK(BM_IdealOurs)->Name("RenderThesisRoom640Ideal__ours")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IdealBrute)->Name("RenderThesisRoom640Ideal__bruteforce")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_KinectFrameOurs)->Name("KinectFrameThesisRoom640__ours")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
