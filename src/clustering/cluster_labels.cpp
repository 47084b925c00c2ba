#include "depth_polygon_nav/clustering/cluster_labels.hpp"

#include <algorithm>

namespace depth_polygon_nav {

std::vector<size_t> finiteIndices(const Points2& points) {
  std::vector<size_t> idx;
  idx.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    if (isFinite(points[i])) idx.push_back(i);
  return idx;
}

int compactLabels(std::vector<int>& labels) {
  std::vector<int> renumber;
  for (int& l : labels) {
    if (l < 0) continue;
    if (static_cast<size_t>(l) >= renumber.size()) renumber.resize(static_cast<size_t>(l) + 1, -1);
    if (renumber[static_cast<size_t>(l)] < 0) {
      renumber[static_cast<size_t>(l)] =
          static_cast<int>(std::count_if(renumber.begin(), renumber.end(), [](int v) { return v >= 0; }));
    }
    l = renumber[static_cast<size_t>(l)];
  }
  return static_cast<int>(std::count_if(renumber.begin(), renumber.end(), [](int v) { return v >= 0; }));
}

}  // namespace depth_polygon_nav
