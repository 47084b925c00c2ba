#include "depth_polygon_nav/sim/polygon_iou.hpp"
#include "depth_polygon_nav/common/errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

namespace depth_polygon_nav {

namespace {
using Intervals = std::vector<std::pair<double, double>>;

// The x-intervals where the row y lies inside the union of `polygons`, sorted and disjoint.
Intervals coverage(const Polygons& polygons, double y) {
  Intervals all;
  std::vector<double> xs;
  for (const auto& poly : polygons) {
    const auto& v = poly.vertices;
    if (v.size() < 3) continue;
    xs.clear();
    for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
      if ((v[i].y() > y) != (v[j].y() > y))
        xs.push_back(v[i].x() + (y - v[i].y()) * (v[j].x() - v[i].x()) / (v[j].y() - v[i].y()));
    }
    std::sort(xs.begin(), xs.end());
    for (size_t k = 0; k + 1 < xs.size(); k += 2) all.emplace_back(xs[k], xs[k + 1]);
  }
  std::sort(all.begin(), all.end());
  Intervals merged;
  for (const auto& iv : all) {
    if (!merged.empty() && iv.first <= merged.back().second)
      merged.back().second = std::max(merged.back().second, iv.second);
    else
      merged.push_back(iv);
  }
  return merged;
}

double length(const Intervals& a) {
  double s = 0.0;
  for (const auto& iv : a) s += iv.second - iv.first;
  return s;
}

double overlap(const Intervals& a, const Intervals& b) {
  double s = 0.0;
  for (size_t i = 0, j = 0; i < a.size() && j < b.size();) {
    s += std::max(0.0, std::min(a[i].second, b[j].second) - std::max(a[i].first, b[j].first));
    if (a[i].second < b[j].second)
      ++i;
    else
      ++j;
  }
  return s;
}
}  // namespace

AreaScore scoreAreas(const Polygons& predicted, const Polygons& truth, double row_spacing) {
  if (!(row_spacing > 0.0) || !std::isfinite(row_spacing)) throw InputError("scoreAreas: row spacing must be > 0");
  double min_y = std::numeric_limits<double>::infinity(), max_y = -min_y;
  for (const Polygons* set : {&predicted, &truth})
    for (const auto& poly : *set)
      if (poly.vertices.size() >= 3)
        for (const auto& p : poly.vertices) {
          min_y = std::min(min_y, p.y());
          max_y = std::max(max_y, p.y());
        }
  AreaScore score;
  if (!(max_y > min_y)) return score;
  const auto rows = static_cast<size_t>(std::ceil((max_y - min_y) / row_spacing));
  const double dy = (max_y - min_y) / static_cast<double>(rows);
  for (size_t r = 0; r < rows; ++r) {
    const double y = min_y + (static_cast<double>(r) + 0.5) * dy;
    const Intervals a = coverage(predicted, y), b = coverage(truth, y);
    const double la = length(a), lb = length(b), lab = overlap(a, b);
    score.predicted_area += la * dy;
    score.truth_area += lb * dy;
    score.intersection_area += lab * dy;
    score.union_area += (la + lb - lab) * dy;
  }
  score.iou = score.union_area > 0.0 ? score.intersection_area / score.union_area : 1.0;
  return score;
}

}  // namespace depth_polygon_nav
