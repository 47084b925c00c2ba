// The default parameter namespace of a strategy instance: its class name in snake case, so
// "depth_polygon_nav/DbscanClustering" reads ~dbscan_clustering/... and "depth_polygon_nav/ConcaveHull" reads
// ~concave_hull/...
#pragma once

#include <cctype>
#include <string>

namespace depth_polygon_nav {

inline std::string strategyNamespace(const std::string& type) {
  const std::string name = type.substr(type.find_last_of('/') + 1);
  auto upper = [&](size_t i) { return std::isupper(static_cast<unsigned char>(name[i])) != 0; };
  auto lowerOrDigit = [&](size_t i) {
    return std::islower(static_cast<unsigned char>(name[i])) || std::isdigit(static_cast<unsigned char>(name[i]));
  };
  std::string out;
  for (size_t i = 0; i < name.size(); ++i) {
    // A word starts at a capital after a lower-case letter or digit ("ConcaveHull"), or at the last capital
    // of an acronym that a lower-case letter follows ("DBSCANClustering" -> dbscan_clustering).
    const bool word_start =
        i > 0 && upper(i) && (lowerOrDigit(i - 1) || (upper(i - 1) && i + 1 < name.size() && lowerOrDigit(i + 1)));
    if (word_start) out += '_';
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(name[i])));
  }
  return out;
}

}  // namespace depth_polygon_nav
