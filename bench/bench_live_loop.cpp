// The live loop on real frames, stage by stage: the 120 frames of test/data/real/tum_fr1_xyz (real_frames.hpp)
// through the depth projection, the world model and the polygonizer, one frame after another, with the shipped
// settings (config/depth_front_end.yaml, config/world_model.yaml), as the nodelets run them. One iteration is the
// whole sequence from an empty world. Counters, from the thread's CPU clock around each stage:
//   depth_ms, world_ms, polygonize_ms   CPU ms per frame of each stage; cluster_ms, hull_ms, smooth_ms split the
//                                       polygonizer's as its own wall-clock timings split (run() times them)
//   core_share_30hz                     the share of one core the three take at the Kinect's 30 Hz
//   LiveLoopReal__ours                  the loop; the polygonizer through PolygonizerMemo, as its nodelet runs it
//   LiveLoopRealStill__ours             the same frame 120 times (a robot at rest): an unchanged world is reused
// scripts/run_benchmarks.sh also runs this binary under callgrind, one stage at a time, and writes each stage's top
// functions to bench_out/profile_<stage>.txt.
#include <benchmark/benchmark.h>

#include <memory>

#include "depth_polygon_nav/clustering/dbscan.hpp"
#include "depth_polygon_nav/common/cpu_time.hpp"
#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/polygon/polygonizer.hpp"
#include "real_frames.hpp"

using namespace depth_polygon_nav;

namespace {

constexpr size_t kFrames = 120;

std::shared_ptr<const Polygonizer> shippedPolygonizer() {
  auto clustering = std::make_shared<DbscanClustering>();
  clustering->initialize("bench", NoParameters());
  auto hull = std::make_shared<ConcaveHull>();
  hull->initialize("bench", NoParameters());
  PolygonizerParams params;
  params.max_polygon_extent = 1.5;  // config/world_model.yaml; the rest are the defaults it lists
  return std::make_shared<const Polygonizer>(clustering, hull, params);
}

struct StageTimes {
  double depth = 0, world = 0, polygonize = 0, cluster = 0, hull = 0, smooth = 0;
};

/// One pass of the loop over frames first, first + step, ... (kFrames of them), adding each stage's CPU time.
void runLoop(size_t step, StageTimes& t) {
  const DepthProjector projector(bench::realFrame(0).camera, bench::realBand(false));
  const auto polygonizer = shippedPolygonizer();
  WorldModel world{WorldModelParams{}};
  PolygonizerMemo memo;
  ProjectionResult frame;
  Points2 message;
  for (size_t k = 0; k < kFrames; ++k) {
    const bench::RealFrame& f = bench::realFrame(k * step);
    double t0 = threadCpuSeconds();
    projector.project(f.view(), f.world_T_optical, frame);
    double t1 = threadCpuSeconds();
    t.depth += t1 - t0;
    const Eigen::Vector3d camera = f.world_T_optical.translation();
    world.update(frame.points, frame.footprint, Point2(camera.x(), camera.y()));
    t0 = threadCpuSeconds();
    t.world += t0 - t1;
    // world_points carries float coordinates; the wrapper converts the message back.
    message.clear();
    for (const auto& p : world.points()) message.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    const PolygonizerResult& r = memo.run(polygonizer, message);
    t1 = threadCpuSeconds();
    t.polygonize += t1 - t0;
    if (!memo.reused()) {
      t.cluster += r.time_ms.cluster_ms * 1e-3;
      t.hull += r.time_ms.hull_ms * 1e-3;
      t.smooth += r.time_ms.smooth_ms * 1e-3;
    }
    benchmark::DoNotOptimize(r.polygons.data());
  }
}

void liveLoop(benchmark::State& state, size_t step) {
  for (size_t k = 0; k < kFrames; ++k) bench::realFrame(k * step);  // read outside the timing
  StageTimes t;
  for (auto _ : state) runLoop(step, t);
  const double frames = static_cast<double>(state.iterations() * kFrames), ms = 1e3 / frames;
  state.counters["depth_ms"] = t.depth * ms;
  state.counters["world_ms"] = t.world * ms;
  state.counters["polygonize_ms"] = t.polygonize * ms;
  const double parts = t.cluster + t.hull + t.smooth, cpu_per_wall = parts > 0 ? t.polygonize / parts : 0.0;
  state.counters["cluster_ms"] = t.cluster * cpu_per_wall * ms;
  state.counters["hull_ms"] = t.hull * cpu_per_wall * ms;
  state.counters["smooth_ms"] = t.smooth * cpu_per_wall * ms;
  state.counters["core_share_30hz"] = (t.depth + t.world + t.polygonize) / frames * 30.0;
}

void LiveLoopReal__ours(benchmark::State& s) { liveLoop(s, 1); }
void LiveLoopRealStill__ours(benchmark::State& s) { liveLoop(s, 0); }

}  // namespace

BENCHMARK(LiveLoopReal__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(LiveLoopRealStill__ours)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
