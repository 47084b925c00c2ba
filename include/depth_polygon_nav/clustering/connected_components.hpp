// Connected components: a disjoint-set forest over elements 0..n-1 (cells of a grid, usually) and the numbering
// of its sets. DBSCAN joins the cells whose core points touch, the obstacle tracker the occupied cells that touch;
// both number what they found in the order of its first member, so labels do not depend on how sets were joined.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace depth_polygon_nav {

class DisjointSets {
 public:
  explicit DisjointSets(size_t n);
  size_t size() const { return parent_.size(); }
  /// The representative of a's set (the smallest element of it); halves the path on the way.
  uint32_t find(uint32_t a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a < b)
      parent_[b] = a;
    else if (b < a)
      parent_[a] = b;
  }

 private:
  std::vector<uint32_t> parent_;
};

/// An element that takes no part in componentLabels().
constexpr uint32_t kNoRank = std::numeric_limits<uint32_t>::max();

/// One label per element: its set's number, 0..k-1 in the order of the smallest `rank` of each set's members
/// (ranks distinct, e.g. the index of an element's first point in the input); -1 for an element ranked kNoRank,
/// and a set without ranked members gets no number. `rank` has one entry per element of `sets`.
std::vector<int> componentLabels(DisjointSets& sets, const std::vector<uint32_t>& rank);

}  // namespace depth_polygon_nav
