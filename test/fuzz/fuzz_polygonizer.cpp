// Fuzz target: the polygonizer pipeline (cluster -> hull -> smooth, with tiling) over fuzzed points, with each
// clustering and hull strategy and fuzzed pipeline settings.
// Promise checked: polygons are numbered from 0, finite, and every label is in range.
#include <memory>
#include <string>

#include "depth_polygon_nav/clustering/dbscan.hpp"
#include "depth_polygon_nav/clustering/euclidean_clustering.hpp"
#include "depth_polygon_nav/clustering/kmeans.hpp"
#include "depth_polygon_nav/hull/alpha_shape.hpp"
#include "depth_polygon_nav/hull/concave_hull.hpp"
#include "depth_polygon_nav/hull/convex_hull.hpp"
#include "depth_polygon_nav/polygon/polygonizer.hpp"
#include "fuzz_input.hpp"

using namespace depth_polygon_nav;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  fuzz::FuzzInput in(data, size);
  std::shared_ptr<ClusteringStrategy> clustering;
  MapParameterSource cluster_params;
  switch (in.byte() % 3) {
    case 0:
      clustering = std::make_shared<DbscanClustering>();
      cluster_params.set("min_points", std::to_string(in.range(0, 6)));
      break;
    case 1:
      clustering = std::make_shared<KMeansClustering>();
      cluster_params.set("k", std::to_string(in.range(1, 6)));
      break;
    default:
      clustering = std::make_shared<EuclideanClustering>();
      cluster_params.set("tolerance", std::to_string(in.real(0.01, 1)));
      break;
  }
  std::shared_ptr<HullStrategy> hull;
  switch (in.byte() % 3) {
    case 0:
      hull = std::make_shared<ConvexHull>();
      break;
    case 1:
      hull = std::make_shared<ConcaveHull>();
      break;
    default:
      hull = std::make_shared<AlphaShape>();
      break;
  }
  PolygonizerParams params;
  params.min_cluster_size = in.range(0, 5);
  params.max_polygon_extent = in.flag() ? 0.0 : in.nasty(0, 3);
  params.smoothing.min_vertex_distance = in.nasty(0, 0.2);
  params.smoothing.collinear_tolerance = in.nasty(0, 0.1);
  params.smoothing.douglas_peucker_tolerance = in.flag() ? 0.0 : in.nasty(0, 0.2);
  const Points2 points = fuzz::fuzzPoints(in, 200);

  fuzz::allowRefusal([&] {
    clustering->initialize("clustering", cluster_params);
    hull->initialize("hull", NoParameters());
    const Polygonizer polygonizer(clustering, hull, params);
    const PolygonizerResult result = polygonizer.run(points);
    if (result.clustering.labels.size() != points.size()) fuzz::fuzzFail("one label per point");
    for (int label : result.clustering.labels)
      if (label < -1 || label >= result.clustering.clusters) fuzz::fuzzFail("label out of range");
    for (size_t i = 0; i < result.polygons.size(); ++i) {
      if (result.polygons[i].id != static_cast<int>(i)) fuzz::fuzzFail("polygon ids not numbered from 0");
      if (result.polygons[i].vertices.empty()) fuzz::fuzzFail("polygon without vertices");
      for (const Point2& v : result.polygons[i].vertices)
        if (!isFinite(v)) fuzz::fuzzFail("non-finite polygon vertex");
    }
  });
  return 0;
}
