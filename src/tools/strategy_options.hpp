// Command-line options of dpn that become strategy parameters ("--min-pts 10" -> min_points = 10,
// "--max-edge 0.1" -> max_edge = 0.1), shared by `dpn cluster` and `dpn polygonize`.
#pragma once

#include <set>
#include <string>

#include "depth_polygon_nav/common/parameters.hpp"
#include "args.hpp"

namespace depth_polygon_nav::tools {

/// Option names (without "--") read by the clustering strategies.
const std::set<std::string>& clusteringOptions();
/// Option names read by the hull strategies and by the smoothing stage.
const std::set<std::string>& hullAndSmoothingOptions();

/// The given options among `names` as parameters, dashes turned into underscores; "--min-pts" is an alias of
/// "--min-points".
MapParameterSource strategyParameters(const Args& args, const std::set<std::string>& names);

/// Help text listing the options of the given sets.
extern const char* const kClusteringOptionsHelp;
extern const char* const kHullOptionsHelp;

}  // namespace depth_polygon_nav::tools
