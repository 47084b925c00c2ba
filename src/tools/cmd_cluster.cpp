// dpn cluster: one clustering strategy, loaded by name through pluginlib, on a points file.
#include <chrono>
#include <iostream>

#include "depth_polygon_nav/io/json_io.hpp"
#include "depth_polygon_nav/ros/strategy_loader.hpp"
#include "depth_polygon_nav/clustering/clustering_strategy.hpp"
#include "command.hpp"
#include "strategy_options.hpp"

namespace depth_polygon_nav::tools {
namespace {

int runCluster(const Args& args) {
  std::set<std::string> known{"points", "out", "method"};
  known.insert(clusteringOptions().begin(), clusteringOptions().end());
  args.allowOnly(known);
  const Points2 points = io::pointsFromJson(io::readJson(args.str("points")), args.str("points"));
  StrategyLoader<ClusteringStrategy> loader("depth_polygon_nav::ClusteringStrategy");
  auto method = loader.create(args.str("method", "DbscanClustering"), "clustering",
                              strategyParameters(args, clusteringOptions()));
  const auto t0 = std::chrono::steady_clock::now();
  const ClusteringResult result = method->cluster(points);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json out{{"labels", result.labels},
                     {"eps", result.eps},
                     {"clusters", result.clusters},
                     {"time_ms", ms},
                     {"method", StrategyLoader<ClusteringStrategy>::fullName(args.str("method", "DbscanClustering"))}};
  io::writeJson(args.str("out"), out);
  std::cout << result.clusters << " clusters, eps " << result.eps << " m, " << ms << " ms\n";
  return 0;
}

DPN_COMMAND("cluster", "cluster a points file with a clustering plugin (DbscanClustering, ...)",
            std::string("usage: dpn cluster --points in.json --out labels.json [--method NAME] [options]\n"
                        "  --points FILE   points as `dpn project` writes them: {\"points\": [[x, y], ...]}\n"
                        "  --out FILE      {\"labels\": [...], \"eps\": E, \"clusters\": N, \"time_ms\": T};\n"
                        "                  one label per input point in input order, -1 = noise\n"
                        "  --method NAME   clustering plugin: DbscanClustering (default), KMeansClustering,\n"
                        "                  EuclideanClustering, AffinityPropagationClustering; the full name\n"
                        "                  (depth_polygon_nav/DbscanClustering) too\n") +
                kClusteringOptionsHelp,
            runCluster);

}  // namespace
}  // namespace depth_polygon_nav::tools
