// Label bookkeeping the clustering strategies share.
#pragma once

#include <vector>
#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

/// Renumbers labels >= 0 to 0..count-1 in order of first appearance; returns count.
int compactLabels(std::vector<int>& labels);

/// Indices of the finite points, ascending (the methods label the others -1).
std::vector<size_t> finiteIndices(const Points2& points);

}  // namespace depth_polygon_nav
