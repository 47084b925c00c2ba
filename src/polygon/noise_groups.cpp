#include "depth_polygon_nav/polygon/noise_groups.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace depth_polygon_nav {

namespace {
/// Union-find with path halving; the root of a set is its smallest index, so groups keep input order.
size_t findRoot(std::vector<size_t>& parent, size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

void unite(std::vector<size_t>& parent, size_t a, size_t b) {
  a = findRoot(parent, a);
  b = findRoot(parent, b);
  if (a == b) return;
  if (a < b)
    parent[b] = a;
  else
    parent[a] = b;
}

uint64_t cellKey(int64_t cx, int64_t cy) {
  return (static_cast<uint64_t>(cx) << 32) ^ (static_cast<uint64_t>(cy) & 0xffffffffULL);
}
}  // namespace

std::vector<Points2> groupNearbyPoints(const Points2& points, double radius, size_t min_points) {
  std::vector<Points2> groups;
  if (points.empty() || !(radius > 0.0)) return groups;
  std::vector<size_t> parent(points.size());
  std::iota(parent.begin(), parent.end(), size_t{0});
  std::unordered_map<uint64_t, std::vector<size_t>> cells;
  const double r2 = radius * radius;
  for (size_t i = 0; i < points.size(); ++i) {
    const auto cx = static_cast<int64_t>(std::floor(points[i].x() / radius));
    const auto cy = static_cast<int64_t>(std::floor(points[i].y() / radius));
    // Earlier points in the 3 x 3 cells around: every pair within the radius is seen once, from its later point.
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = cells.find(cellKey(cx + dx, cy + dy));
        if (it == cells.end()) continue;
        for (size_t j : it->second)
          if ((points[i] - points[j]).squaredNorm() <= r2) unite(parent, i, j);
      }
    cells[cellKey(cx, cy)].push_back(i);
  }
  std::vector<size_t> group_of(points.size(), SIZE_MAX);
  std::vector<Points2> all;
  for (size_t i = 0; i < points.size(); ++i) {
    const size_t root = findRoot(parent, i);
    if (group_of[root] == SIZE_MAX) {
      group_of[root] = all.size();
      all.emplace_back();
    }
    all[group_of[root]].push_back(points[i]);
  }
  for (auto& g : all)
    if (g.size() >= min_points) groups.push_back(std::move(g));
  return groups;
}

Points2 paddedCorners(const Points2& points, double padding) {
  Points2 out;
  out.reserve(points.size() * 4);
  for (const Point2& p : points) {
    out.emplace_back(p.x() - padding, p.y() - padding);
    out.emplace_back(p.x() + padding, p.y() - padding);
    out.emplace_back(p.x() + padding, p.y() + padding);
    out.emplace_back(p.x() - padding, p.y() + padding);
  }
  // Neighbouring cells share corners; a hull gets each once.
  std::sort(out.begin(), out.end(),
            [](const Point2& a, const Point2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace depth_polygon_nav
