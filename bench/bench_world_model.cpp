// One world-model update (thesis 3.1.6) against 25k stored points: ours (grid-hashed store, cheap bound in
// front of the footprint test) against what a ROS user would write with PCL: erase-remove over a
// pcl::PointCloud with the footprint test, append the frame, pcl::VoxelGrid at the same resolution.
//
// Scene: a 10 m x 10 m room with furniture, points filling the obstacles' top-down footprints (that is what
// the in-band pixels of a depth frame project to), the robot in the middle, one 58 degree view; frames of the
// thesis's size (~9.7k points) and of full Kinect resolution (~155k).
#include <benchmark/benchmark.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "depth_polygon_nav/world/world_model.hpp"

using namespace depth_polygon_nav;

namespace {

constexpr double kResolution = 0.01;
constexpr size_t kStored = 25000;

struct Scene {
  Points2 stored;      ///< kStored distinct grid cells
  Points2 frame;       ///< one frame of the thesis's size (~9.7k points: 30 in-band rows)
  Points2 full_frame;  ///< one full-resolution Kinect frame (~155k points: 480 rows, as DepthToPoints gives)
  ViewFootprint footprint;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene sc;
    std::mt19937 rng(3);
    struct Box {
      double x0, y0, x1, y1;
    };
    const Box boxes[] = {{-5, -5, 5, -4.9},      {-5, 4.9, 5, 5},      {-5, -5, -4.9, 5}, {4.9, -5, 5, 5},  // walls
                         {1.5, -0.6, 2.0, -0.1}, {2.5, 0.3, 3.0, 0.8},                     // two chairs ahead
                         {-3, 2, -1.5, 2.8},     {-1, -4.5, 1, -3.8},  {3.5, 2, 4.8, 4}};  // desks, bookcase
    std::vector<double> area;
    for (const auto& b : boxes) area.push_back((b.x1 - b.x0) * (b.y1 - b.y0));
    std::discrete_distribution<int> pick(area.begin(), area.end());
    std::uniform_real_distribution<double> u(0.0, 1.0);
    WorldModelParams p;
    p.mode = WorldUpdateMode::kAWR;
    p.resolution = kResolution;
    p.window_radius = 0.0;
    WorldModel dedup(p);
    while (dedup.size() < kStored) {
      const Box& b = boxes[pick(rng)];
      dedup.update({Point2(b.x0 + u(rng) * (b.x1 - b.x0), b.y0 + u(rng) * (b.y1 - b.y0))}, ViewFootprint{},
                   Point2::Zero());
    }
    sc.stored = dedup.points();

    // The view: 64 bearings over 58 degrees along +x; each ends 5 cm behind the nearest stored point.
    ViewFootprint& f = sc.footprint;
    const int columns = 64;
    const double half = 29.0 * M_PI / 180.0, step = 2 * half / (columns - 1);
    for (int i = 0; i < columns; ++i) {
      f.bearings.push_back(-half + i * step);
      f.near.push_back(0.6);
      f.far.push_back(3.5);
    }
    for (const auto& q : sc.stored) {
      const double b = std::atan2(q.y(), q.x());
      const int c = static_cast<int>(std::lround((b + half) / step));
      if (c >= 0 && c < columns) f.far[c] = std::min(f.far[c], q.norm() + 0.05);
    }
    // The frames: 640 image columns, each pixel hitting the nearest obstacle of its column with 1 cm noise,
    // in row-major image order as DepthToPoints emits them.
    const int pixels_x = 640;
    const double pixel_step = 2 * half / (pixels_x - 1);
    std::vector<double> hit(pixels_x, 3.5);
    for (const auto& q : sc.stored) {
      const int c = static_cast<int>(std::lround((std::atan2(q.y(), q.x()) + half) / pixel_step));
      if (c >= 0 && c < pixels_x) hit[c] = std::min(hit[c], q.norm());
    }
    std::normal_distribution<double> noise(0.0, 0.01);
    auto render = [&](int rows, Points2& out) {
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < pixels_x; ++c) {
          if (hit[c] >= 3.5) continue;  // nothing in range along this column
          const double b = -half + c * pixel_step, range = hit[c] + std::abs(noise(rng));
          out.emplace_back(range * std::cos(b) + noise(rng) / 4, range * std::sin(b) + noise(rng) / 4);
        }
    };
    render(30, sc.frame);
    render(480, sc.full_frame);
    return sc;
  }();
  return s;
}

void setCounters(benchmark::State& state, size_t total, const Points2& frame) {
  state.counters["stored"] = static_cast<double>(total);
  state.counters["frame"] = static_cast<double>(frame.size());
}

void runOurs(benchmark::State& state, WorldUpdateMode mode, const Points2& frame) {
  const Scene& sc = scene();
  WorldModelParams p;
  p.mode = mode;
  p.resolution = kResolution;
  p.window_radius = 0.0;
  WorldModel model(p);
  model.replace(sc.stored);
  for (int i = 0; i < 20; ++i) model.update(frame, sc.footprint, Point2::Zero());  // steady state
  for (auto _ : state) {
    const WorldUpdateStats s = model.update(frame, sc.footprint, Point2::Zero());
    benchmark::DoNotOptimize(s.total);
  }
  setCounters(state, model.size(), frame);
}

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

void appendFrame(Cloud& cloud, const Points2& frame) {
  for (const auto& q : frame) cloud.push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()), 0.f));
}

void voxelize(Cloud::Ptr& cloud) {
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  grid.setLeafSize(static_cast<float>(kResolution), static_cast<float>(kResolution), 1.0f);
  grid.setInputCloud(cloud);
  Cloud::Ptr out(new Cloud);
  grid.filter(*out);
  cloud = out;
}

void runPcl(benchmark::State& state, WorldUpdateMode mode, const Points2& frame) {
  const Scene& sc = scene();
  Cloud::Ptr world(new Cloud);
  appendFrame(*world, sc.stored);
  auto step = [&] {
    if (mode == WorldUpdateMode::kFRA) {
      auto& pts = world->points;
      pts.erase(std::remove_if(pts.begin(), pts.end(),
                               [&](const pcl::PointXYZ& q) { return sc.footprint.contains(Point2(q.x, q.y)); }),
                pts.end());
      world->width = static_cast<uint32_t>(pts.size());
      world->height = 1;
    }
    appendFrame(*world, frame);
    voxelize(world);
  };
  for (int i = 0; i < 20; ++i) step();
  for (auto _ : state) {
    step();
    benchmark::DoNotOptimize(world->size());
  }
  setCounters(state, world->size(), frame);
}

void FraUpdate25k__ours(benchmark::State& s) { runOurs(s, WorldUpdateMode::kFRA, scene().frame); }
void FraUpdate25k__pcl_erase_voxelgrid(benchmark::State& s) { runPcl(s, WorldUpdateMode::kFRA, scene().frame); }
void AwrUpdate25k__ours(benchmark::State& s) { runOurs(s, WorldUpdateMode::kAWR, scene().frame); }
void AwrUpdate25k__pcl_voxelgrid(benchmark::State& s) { runPcl(s, WorldUpdateMode::kAWR, scene().frame); }
void FraFullFrame25k__ours(benchmark::State& s) { runOurs(s, WorldUpdateMode::kFRA, scene().full_frame); }
void FraFullFrame25k__pcl_erase_voxelgrid(benchmark::State& s) { runPcl(s, WorldUpdateMode::kFRA, scene().full_frame); }

}  // namespace

BENCHMARK(FraUpdate25k__ours)->Unit(benchmark::kMicrosecond);
BENCHMARK(FraUpdate25k__pcl_erase_voxelgrid)->Unit(benchmark::kMicrosecond);
BENCHMARK(AwrUpdate25k__ours)->Unit(benchmark::kMicrosecond);
BENCHMARK(AwrUpdate25k__pcl_voxelgrid)->Unit(benchmark::kMicrosecond);
BENCHMARK(FraFullFrame25k__ours)->Unit(benchmark::kMicrosecond);
BENCHMARK(FraFullFrame25k__pcl_erase_voxelgrid)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
