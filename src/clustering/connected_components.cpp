#include "depth_polygon_nav/clustering/connected_components.hpp"

#include <algorithm>
#include <numeric>
#include <string>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

DisjointSets::DisjointSets(size_t n) {
  if (n >= kNoRank) throw InputError("connected components: " + std::to_string(n) + " elements do not fit 32 bits");
  parent_.resize(n);
  std::iota(parent_.begin(), parent_.end(), 0u);
}

std::vector<int> componentLabels(DisjointSets& sets, const std::vector<uint32_t>& rank) {
  const size_t n = sets.size();
  if (rank.size() != n)
    throw InputError("connected components: " + std::to_string(rank.size()) + " ranks for " + std::to_string(n) +
                     " elements");
  std::vector<uint32_t> first(n, kNoRank);  // root -> the smallest rank in its set
  for (uint32_t e = 0; e < n; ++e)
    if (rank[e] != kNoRank) {
      uint32_t& f = first[sets.find(e)];
      f = std::min(f, rank[e]);
    }
  std::vector<uint32_t> roots;
  for (uint32_t r = 0; r < n; ++r)
    if (first[r] != kNoRank) roots.push_back(r);
  std::sort(roots.begin(), roots.end(), [&](uint32_t a, uint32_t b) { return first[a] < first[b]; });
  std::vector<int> number(n, -1);  // root -> its set's label
  for (size_t k = 0; k < roots.size(); ++k) number[roots[k]] = static_cast<int>(k);
  std::vector<int> label(n, -1);
  for (uint32_t e = 0; e < n; ++e)
    if (rank[e] != kNoRank) label[e] = number[sets.find(e)];
  return label;
}

}  // namespace depth_polygon_nav
