#include "strategy_options.hpp"

#include <algorithm>

namespace depth_polygon_nav::tools {

const std::set<std::string>& clusteringOptions() {
  static const std::set<std::string> names{"eps",
                                           "min-pts",
                                           "min-points",
                                           "min-eps",
                                           "k",
                                           "seed",
                                           "max-iterations",
                                           "tolerance",
                                           "min-cluster-size",
                                           "max-cluster-size",
                                           "max-points",
                                           "damping",
                                           "convergence-iterations",
                                           "preference"};
  return names;
}

const std::set<std::string>& hullAndSmoothingOptions() {
  static const std::set<std::string> names{"max-edge", "alpha-radius", "min-vertex-distance", "collinear-tolerance",
                                           "douglas-peucker-tolerance"};
  return names;
}

MapParameterSource strategyParameters(const Args& args, const std::set<std::string>& names) {
  MapParameterSource params;
  for (const auto& name : names) {
    if (!args.has(name)) continue;
    std::string key = name == "min-pts" ? "min-points" : name;
    std::replace(key.begin(), key.end(), '-', '_');
    params.set(key, args.str(name));
  }
  return params;
}

const char* const kClusteringOptionsHelp =
    "clustering options (each method reads its own):\n"
    "  DbscanClustering     --eps M (0 = eq. 3.16)  --min-pts N (default 10)  --min-eps M (default 0.001)\n"
    "  KMeansClustering     --k K (default 8)  --seed S (default 1)  --max-iterations N (default 100)\n"
    "  EuclideanClustering  --tolerance M (default 0.05)  --min-cluster-size N  --max-cluster-size N\n"
    "  AffinityPropagationClustering  --max-points N (default 400)  --damping D (default 0.9)  --preference P\n"
    "                       --max-iterations N (default 200)  --convergence-iterations N (default 15)\n";

const char* const kHullOptionsHelp =
    "hull options:\n"
    "  ConcaveHull          --max-edge M (default 0.1)\n"
    "  AlphaShape           --alpha-radius M (default 0 = smallest alpha with one outline around all points)\n"
    "smoothing options:\n"
    "  --min-vertex-distance M (default 0.01)  --collinear-tolerance M (default 0.005)\n"
    "  --douglas-peucker-tolerance M (default 0 = off)\n";

}  // namespace depth_polygon_nav::tools
