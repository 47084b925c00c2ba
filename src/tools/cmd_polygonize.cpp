// dpn polygonize: the Polygonizer pipeline (cluster -> hull -> smooth) on a points file, strategies loaded by
// name through pluginlib as the nodelet does.
#include <iostream>

#include "depth_polygon_nav/polygon/polygonizer.hpp"
#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "command.hpp"
#include "strategy_options.hpp"

namespace depth_polygon_nav::tools {
namespace {

int runPolygonize(const Args& args) {
  std::set<std::string> known{"points", "out", "clustering", "hull", "min-polygon-points", "max-extent"};
  known.insert(clusteringOptions().begin(), clusteringOptions().end());
  known.insert(hullAndSmoothingOptions().begin(), hullAndSmoothingOptions().end());
  args.allowOnly(known);
  const nlohmann::json input = io::readJson(args.str("points"));
  const Points2 points = io::pointsFromJson(input, args.str("points"));
  const int min_points = args.integer("min-polygon-points", 3);
  if (min_points < 1) throw UsageError("--min-polygon-points must be >= 1");
  // The nodelet's names for the pipeline's own settings, over the hull and smoothing options.
  MapParameterSource pipeline;
  pipeline.set("min_cluster_size", std::to_string(min_points));
  if (args.has("max-extent")) {
    args.num("max-extent", 0.0);  // a usage error when it is not a number
    pipeline.set("max_polygon_extent", args.str("max-extent"));
  }

  // Loaders first: they must outlive the strategies they create.
  StrategyLoader<ClusteringStrategy> clustering_loader("depth_polygon_nav::ClusteringStrategy");
  StrategyLoader<HullStrategy> hull_loader("depth_polygon_nav::HullStrategy");
  const auto hull_and_smoothing = strategyParameters(args, hullAndSmoothingOptions());
  Polygonizer polygonizer(clustering_loader.create(args.str("clustering", "DbscanClustering"), "clustering",
                                                   strategyParameters(args, clusteringOptions())),
                          hull_loader.create(args.str("hull", "ConcaveHull"), "hull", hull_and_smoothing),
                          PolygonizerParams::from(LayeredParameterSource(pipeline, hull_and_smoothing)));
  const PolygonizerResult result = polygonizer.run(points);

  nlohmann::json out{{"frame", input.is_object() ? input.value("frame", "world") : "world"},
                     {"polygons", io::polygonsToJson(result.polygons)},
                     {"clusters", result.clustering.clusters},
                     {"eps", result.clustering.eps},
                     {"time_ms",
                      {{"cluster", result.time_ms.cluster_ms},
                       {"hull", result.time_ms.hull_ms},
                       {"smooth", result.time_ms.smooth_ms}}}};
  io::writeJson(args.str("out"), out);
  size_t vertices = 0;
  for (const auto& p : result.polygons) vertices += p.vertices.size();
  std::cout << result.clustering.clusters << " clusters, " << result.polygons.size() << " polygons, " << vertices
            << " vertices; ms: cluster " << result.time_ms.cluster_ms << ", hull " << result.time_ms.hull_ms
            << ", smooth " << result.time_ms.smooth_ms << "\n";
  return 0;
}

DPN_COMMAND("polygonize", "points file -> obstacle polygons (cluster, hull, smooth)",
            std::string("usage: dpn polygonize --points in.json --out polygons.json [--clustering NAME] "
                        "[--hull NAME] [options]\n"
                        "  --points FILE          points as `dpn project` writes them\n"
                        "  --out FILE             {\"polygons\": [{\"id\": i, \"vertices\": [[x, y], ...]}],\n"
                        "                         \"clusters\": N, \"time_ms\": {\"cluster\", \"hull\", \"smooth\"}}\n"
                        "  --clustering NAME      clustering plugin: DbscanClustering (default), KMeansClustering,\n"
                        "                         EuclideanClustering, AffinityPropagationClustering\n"
                        "  --hull NAME            hull plugin: ConvexHull, ConcaveHull (default), AlphaShape\n"
                        "  --min-polygon-points N clusters with fewer points get no polygon (default 3)\n"
                        "  --max-extent M         hull clusters larger than M metres per M x M tile (default 0 = off)\n"
                        "polygons are counter-clockwise, numbered from 0.\n") +
                kClusteringOptionsHelp + kHullOptionsHelp,
            runPolygonize);

}  // namespace
}  // namespace depth_polygon_nav::tools
