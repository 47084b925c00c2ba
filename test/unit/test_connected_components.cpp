// The connected-components helper DBSCAN and the obstacle tracker share: sets joined in any order give the
// same components, numbered by their first member, against a breadth-first search over the same edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include "depth_polygon_nav/clustering/connected_components.hpp"
#include "depth_polygon_nav/common/errors.hpp"

using namespace depth_polygon_nav;

namespace {

/// Components by breadth-first search, numbered in the order of their smallest ranked member; -1 unranked.
std::vector<int> reference(size_t n, const std::vector<std::pair<uint32_t, uint32_t>>& edges,
                           const std::vector<uint32_t>& rank) {
  std::vector<std::vector<uint32_t>> next(n);
  for (const auto& [a, b] : edges) {
    next[a].push_back(b);
    next[b].push_back(a);
  }
  std::vector<int> component(n, -1);
  int count = 0;
  for (uint32_t s = 0; s < n; ++s) {
    if (component[s] >= 0) continue;
    std::queue<uint32_t> q;
    q.push(s);
    component[s] = count;
    while (!q.empty()) {
      const uint32_t e = q.front();
      q.pop();
      for (const uint32_t f : next[e])
        if (component[f] < 0) {
          component[f] = count;
          q.push(f);
        }
    }
    ++count;
  }
  std::map<int, uint32_t> first;  // component -> its smallest rank
  for (uint32_t e = 0; e < n; ++e) {
    if (rank[e] == kNoRank) continue;
    const auto [it, added] = first.try_emplace(component[e], rank[e]);
    if (!added) it->second = std::min(it->second, rank[e]);
  }
  std::vector<std::pair<uint32_t, int>> order;
  for (const auto& [c, r] : first) order.emplace_back(r, c);
  std::sort(order.begin(), order.end());
  std::map<int, int> number;
  for (size_t k = 0; k < order.size(); ++k) number[order[k].second] = static_cast<int>(k);
  std::vector<int> label(n, -1);
  for (uint32_t e = 0; e < n; ++e)
    if (rank[e] != kNoRank) label[e] = number[component[e]];
  return label;
}

}  // namespace

TEST(DisjointSets, JoinsTransitivelyAndTheSmallestElementRepresentsItsSet) {
  DisjointSets sets(6);
  EXPECT_EQ(sets.size(), 6u);
  sets.unite(4, 2);
  sets.unite(5, 4);
  sets.unite(3, 3);
  EXPECT_EQ(sets.find(5), 2u);
  EXPECT_EQ(sets.find(4), 2u);
  EXPECT_EQ(sets.find(3), 3u);
  sets.unite(5, 0);
  for (const uint32_t e : {0u, 2u, 4u, 5u}) EXPECT_EQ(sets.find(e), 0u) << e;
  EXPECT_EQ(sets.find(1), 1u);
}

TEST(ComponentLabels, NumbersSetsByTheirSmallestRankAndLeavesUnrankedElementsOut) {
  DisjointSets sets(5);
  sets.unite(0, 3);
  sets.unite(1, 4);
  // {0, 3}: ranks 7, 2 -> 2; {1, 4}: ranks 5, - -> 5; {2}: unranked, no number.
  const std::vector<int> labels = componentLabels(sets, {7, 5, kNoRank, 2, kNoRank});
  EXPECT_EQ(labels, (std::vector<int>{0, 1, -1, 0, -1}));
  DisjointSets empty(0);
  EXPECT_TRUE(componentLabels(empty, {}).empty());
  EXPECT_THROW(componentLabels(sets, {1, 2}), InputError);
}

TEST(ComponentLabels, AgreeWithABreadthFirstSearchWhateverTheOrderOfTheJoins) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t n = 1 + rng() % 60;
    std::vector<std::pair<uint32_t, uint32_t>> edges(rng() % (n + 1));
    for (auto& e : edges) e = {static_cast<uint32_t>(rng() % n), static_cast<uint32_t>(rng() % n)};
    std::vector<uint32_t> rank(n);
    std::iota(rank.begin(), rank.end(), 100u);
    std::shuffle(rank.begin(), rank.end(), rng);
    for (auto& r : rank)
      if (rng() % 4 == 0) r = kNoRank;
    const std::vector<int> expected = reference(n, edges, rank);
    for (int order = 0; order < 2; ++order) {
      std::shuffle(edges.begin(), edges.end(), rng);
      DisjointSets sets(n);
      for (const auto& [a, b] : edges) order ? sets.unite(b, a) : sets.unite(a, b);
      EXPECT_EQ(componentLabels(sets, rank), expected) << "trial " << trial;
    }
  }
}
