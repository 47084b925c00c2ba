// Polygonizer speed (thesis 3.1.4-3.1.5: DBSCAN, hull, smoothing), with the time of each stage as counters.
//
// Input "Kinect": the world points after the thesis's start-up sweep of the thesis room (kinect_world.hpp).
//   PolygonizeKinect24k__ours          DBSCAN (eq. 3.16 eps, N_min 10) + ConcaveHull (max_edge 0.1) + smoothing
//   PolygonizeKinect24kTiled__ours     the same with max_polygon_extent 1.5 m, as config/world_model.yaml runs it
//   PolygonizeKinectRooms__ours/N      N/24000 copies of the room side by side, one sweep each (scaling)
//   HullKinect24k__ours                the hull stage alone on the DBSCAN clusters of the 24k input; next to it
//   HullKinect24k__pcl_concave_hull    pcl::ConcaveHull (qhull Delaunay, alpha = max_edge / 2) on the same clusters
//   HullKinect24k__cgal_alpha_shape    CGAL's alpha shape with the same radius (our AlphaShape plugin)
//   SmoothKinect24k__ours              the smoothing stage alone (default settings) on those concave hulls
//   PolygonizeKinectUnchanged__ours    the nodelet's run (tiled at 1.5 m, through PolygonizerMemo) on the same world
//                                      as its last message; next to it __fresh, the same pipeline polygonizing it
// Input "real": real Kinect frames of test/data/real/tum_fr1_xyz (a desk seen from above; real_frames.hpp), with the
// shipped settings throughout (0.5-3.5 m, band 0.05-1.5 m, FRA world model at 1 cm, tiles of 1.5 m):
//   PolygonizeReal24k__ours            the world after the first frames of the sweep (every 4th), once it holds 24k
//   HullReal24k__ours, __pcl_concave_hull, __cgal_alpha_shape   the hull stage alone on its clusters, as above
//   PolygonizeRealFrame__ours          every in-band point of one frame, not deduplicated, with the band raised onto
//                                      the desk top (h_min 0.81 m): 74k points
//   PolygonizeRealUnchanged__ours      the 24k world as the last message, through PolygonizerMemo; next to it __fresh
// Input "long wall": one straight wall N / 300 m long as the world model holds it after driving along it (range
// noise of the Kinect at 2-3.5 m, one point per 1 cm cell): a single outline of thousands of vertices.
//   PolygonizeLongWall__ours/N         the pipeline; its slope shows how the hull and smoothing grow with outline
//   length
// Input "synthetic": the furnished room of sim/synthetic_scene.hpp (24k points, 1 cm noise).
//   Polygonize24k{Convex,Concave,Alpha}__ours   the pipeline with each hull
#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/surface/concave_hull.h>

#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "depth_polygon_nav/clustering/dbscan.hpp"
#include "depth_polygon_nav/hull/alpha_shape.hpp"
#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/hull/convex_hull.hpp"
#include "depth_polygon_nav/polygon/polygonizer.hpp"
#include "depth_polygon_nav/sim/synthetic_scene.hpp"
#include "depth_polygon_nav/world/world_model.hpp"
#include "kinect_world.hpp"
#include "real_frames.hpp"

using namespace depth_polygon_nav;
using bench::kinectPoints;
using bench::realBand;

namespace {

constexpr double kMaxEdge = 0.1;  // ConcaveHull's default, as config/world_model.yaml sets it

const Points2& syntheticPoints() {
  static const Points2 points = [] {
    SyntheticSceneParams p;
    p.points_per_room = 24000;
    return makeSyntheticScene(p).points;
  }();
  return points;
}

const Points2& real24k() {
  static const Points2 points = bench::realWorldPoints(realBand(false), 24000);
  return points;
}

const Points2& realFrameRaised() {
  static const Points2 points = [] {
    DepthProjectionParams p = realBand(false);
    p.h_min = 0.81;  // the desk top (0.76 m) as the floor: what stands on it
    return bench::realFramePoints(p);
  }();
  return points;
}

const Points2& longWall(size_t n) {
  static std::map<size_t, Points2> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  const double length = static_cast<double>(n) / 300.0;
  std::mt19937 rng(static_cast<unsigned>(n));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> unit(0.0, 1.0);
  WorldModelParams p;
  p.mode = WorldUpdateMode::kAWR;
  p.window_radius = 0.0;
  WorldModel world(p);
  while (world.size() < n) {
    Points2 batch;
    for (int k = 0; k < 1000; ++k) {
      const double range = 2.0 + 1.5 * u(rng);  // the Kinect's disparity noise: about 1.5 mm r^2
      batch.emplace_back(length * u(rng), 0.0015 * range * range * unit(rng));
    }
    world.update(batch, ViewFootprint{}, Point2::Zero());
  }
  Points2 pts = world.points();
  pts.resize(n);
  return cache.emplace(n, std::move(pts)).first->second;
}

template <class T>
std::shared_ptr<T> make(const ParameterSource& params = NoParameters()) {
  auto s = std::make_shared<T>();
  s->initialize("bench", params);
  return s;
}

void runPipeline(benchmark::State& state, const Points2& pts, const Polygonizer& polygonizer) {
  PolygonizerTiming sum;
  size_t vertices = 0, polygons = 0;
  for (auto _ : state) {
    PolygonizerResult r = polygonizer.run(pts);
    sum.cluster_ms += r.time_ms.cluster_ms;
    sum.hull_ms += r.time_ms.hull_ms;
    sum.smooth_ms += r.time_ms.smooth_ms;
    vertices = 0;
    for (const auto& p : r.polygons) vertices += p.vertices.size();
    polygons = r.polygons.size();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["cluster_ms"] = sum.cluster_ms / n;
  state.counters["hull_ms"] = sum.hull_ms / n;
  state.counters["smooth_ms"] = sum.smooth_ms / n;
  state.counters["points"] = static_cast<double>(pts.size());
  state.counters["polygons"] = static_cast<double>(polygons);
  state.counters["vertices"] = static_cast<double>(vertices);
}

Polygonizer concavePipeline(double max_extent) {
  return Polygonizer(make<DbscanClustering>(), make<ConcaveHull>(), SmoothingParams{}, 3, max_extent);
}

void PolygonizeKinect24k__ours(benchmark::State& s) { runPipeline(s, kinectPoints(1), concavePipeline(0.0)); }
void PolygonizeKinect24kTiled__ours(benchmark::State& s) { runPipeline(s, kinectPoints(1), concavePipeline(1.5)); }
void PolygonizeKinectRooms__ours(benchmark::State& s) {
  runPipeline(s, kinectPoints(static_cast<int>(s.range(0) / 24000)), concavePipeline(0.0));
}

void PolygonizeLongWall__ours(benchmark::State& s) {
  runPipeline(s, longWall(static_cast<size_t>(s.range(0))), concavePipeline(0.0));
}

// The clusters of an input with at least 3 points, as the pipeline hulls them.
std::vector<Points2> clustersOf(const Points2& pts) {
  const ClusteringResult r = make<DbscanClustering>()->cluster(pts);
  std::vector<Points2> members(static_cast<size_t>(r.clusters));
  for (size_t k = 0; k < pts.size(); ++k)
    if (r.labels[k] >= 0) members[static_cast<size_t>(r.labels[k])].push_back(pts[k]);
  std::vector<Points2> out;
  for (auto& m : members)
    if (m.size() >= 3) out.push_back(std::move(m));
  return out;
}
const std::vector<Points2>& kinectClusters() {
  static const std::vector<Points2> clusters = clustersOf(kinectPoints(1));
  return clusters;
}
const std::vector<Points2>& realClusters() {
  static const std::vector<Points2> clusters = clustersOf(real24k());
  return clusters;
}

template <class F>
void runHulls(benchmark::State& state, const std::vector<Points2>& clusters, F&& hull) {
  size_t vertices = 0, points = 0;
  for (const auto& c : clusters) points += c.size();
  for (auto _ : state) {
    vertices = 0;
    for (const auto& c : clusters) vertices += hull(c);
  }
  state.counters["clusters"] = static_cast<double>(clusters.size());
  state.counters["points"] = static_cast<double>(points);
  state.counters["vertices"] = static_cast<double>(vertices);
}

void HullKinect24k__ours(benchmark::State& s) {
  runHulls(s, kinectClusters(), [](const Points2& c) { return concaveHull(c, kMaxEdge).size(); });
}
void HullReal24k__ours(benchmark::State& s) {
  runHulls(s, realClusters(), [](const Points2& c) { return concaveHull(c, kMaxEdge).size(); });
}

void HullKinect24k__cgal_alpha_shape(benchmark::State& s) {
  runHulls(s, kinectClusters(), [](const Points2& c) { return alphaShapeHull(c, kMaxEdge / 2).size(); });
}
void HullReal24k__cgal_alpha_shape(benchmark::State& s) {
  runHulls(s, realClusters(), [](const Points2& c) { return alphaShapeHull(c, kMaxEdge / 2).size(); });
}

void SmoothKinect24k__ours(benchmark::State& s) {
  static const std::vector<Points2> hulls = [] {
    std::vector<Points2> out;
    for (const auto& c : kinectClusters()) out.push_back(concaveHull(c, kMaxEdge));
    return out;
  }();
  size_t k = 0;
  runHulls(s, kinectClusters(),
           [&](const Points2&) { return smoothPolygon(hulls[k++ % hulls.size()], SmoothingParams{}).size(); });
}

// As a PCL user would hull a cluster already in PCL form: the cloud conversion is outside the timing.
void pclConcaveHulls(benchmark::State& s, const std::vector<Points2>& clusters) {
  std::vector<pcl::PointCloud<pcl::PointXYZ>::Ptr> clouds;
  for (const auto& c : clusters) {
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const auto& p : c) cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.f));
    clouds.push_back(cloud);
  }
  size_t k = 0;
  runHulls(s, clusters, [&](const Points2&) {
    pcl::ConcaveHull<pcl::PointXYZ> hull;
    hull.setInputCloud(clouds[k++ % clouds.size()]);
    hull.setAlpha(kMaxEdge / 2);
    hull.setDimension(2);
    pcl::PointCloud<pcl::PointXYZ> out;
    hull.reconstruct(out);
    return out.size();
  });
}
void HullKinect24k__pcl_concave_hull(benchmark::State& s) { pclConcaveHulls(s, kinectClusters()); }
void HullReal24k__pcl_concave_hull(benchmark::State& s) { pclConcaveHulls(s, realClusters()); }

// An unchanged world costs the comparison of its points with the last message's; fresh is what every message cost.
void polygonizeUnchanged(benchmark::State& s, const Points2& pts) {
  const auto polygonizer = std::make_shared<const Polygonizer>(concavePipeline(1.5));
  PolygonizerMemo memo;
  memo.run(polygonizer, pts);
  size_t polygons = 0;
  for (auto _ : s) {
    const Points2 message = pts;  // a new message with the same content, as the wrapper converts one
    polygons = memo.run(polygonizer, message).polygons.size();
  }
  if (memo.reuses() != static_cast<uint64_t>(s.iterations())) s.SkipWithError("the unchanged world was polygonized");
  s.counters["points"] = static_cast<double>(pts.size());
  s.counters["polygons"] = static_cast<double>(polygons);
}
void polygonizeFresh(benchmark::State& s, const Points2& pts) {
  const Polygonizer polygonizer = concavePipeline(1.5);
  size_t polygons = 0;
  for (auto _ : s) {
    const Points2 message = pts;
    polygons = polygonizer.run(message).polygons.size();
  }
  s.counters["points"] = static_cast<double>(pts.size());
  s.counters["polygons"] = static_cast<double>(polygons);
}
void PolygonizeKinectUnchanged__ours(benchmark::State& s) { polygonizeUnchanged(s, kinectPoints(1)); }
void PolygonizeKinectUnchanged__fresh(benchmark::State& s) { polygonizeFresh(s, kinectPoints(1)); }
void PolygonizeRealUnchanged__ours(benchmark::State& s) { polygonizeUnchanged(s, real24k()); }
void PolygonizeRealUnchanged__fresh(benchmark::State& s) { polygonizeFresh(s, real24k()); }

void PolygonizeReal24k__ours(benchmark::State& s) { runPipeline(s, real24k(), concavePipeline(1.5)); }
void PolygonizeRealFrame__ours(benchmark::State& s) { runPipeline(s, realFrameRaised(), concavePipeline(1.5)); }

template <class Hull>
void polygonizeSynthetic(benchmark::State& state) {
  runPipeline(state, syntheticPoints(), Polygonizer(make<DbscanClustering>(), make<Hull>()));
}
void Polygonize24kConvex__ours(benchmark::State& s) { polygonizeSynthetic<ConvexHull>(s); }
void Polygonize24kConcave__ours(benchmark::State& s) { polygonizeSynthetic<ConcaveHull>(s); }
void Polygonize24kAlpha__ours(benchmark::State& s) { polygonizeSynthetic<AlphaShape>(s); }

}  // namespace

BENCHMARK(PolygonizeKinect24k__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(PolygonizeKinect24kTiled__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(PolygonizeKinectRooms__ours)->Arg(24000)->Arg(48000)->Arg(96000)->Arg(120000)->Unit(benchmark::kMillisecond);
BENCHMARK(PolygonizeLongWall__ours)->Arg(3000)->Arg(6000)->Arg(12000)->Arg(24000)->Unit(benchmark::kMillisecond);
BENCHMARK(HullKinect24k__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(HullKinect24k__pcl_concave_hull)->Unit(benchmark::kMillisecond);
BENCHMARK(HullKinect24k__cgal_alpha_shape)->Unit(benchmark::kMillisecond);
BENCHMARK(SmoothKinect24k__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(PolygonizeKinectUnchanged__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(PolygonizeKinectUnchanged__fresh)->Unit(benchmark::kMillisecond);
BENCHMARK(PolygonizeReal24k__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(HullReal24k__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(HullReal24k__pcl_concave_hull)->Unit(benchmark::kMillisecond);
BENCHMARK(HullReal24k__cgal_alpha_shape)->Unit(benchmark::kMillisecond);
BENCHMARK(PolygonizeRealFrame__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(PolygonizeRealUnchanged__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(PolygonizeRealUnchanged__fresh)->Unit(benchmark::kMillisecond);
BENCHMARK(Polygonize24kConvex__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(Polygonize24kConcave__ours)->Unit(benchmark::kMillisecond);
BENCHMARK(Polygonize24kAlpha__ours)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
