// A polygon's vertex ring under insertions and removals, with its edges on a uniform grid: whether a new
// segment touches the ring then costs the edges near that segment instead of every edge (the guards of the
// concave hull's carving and of smoothing, and isSimplePolygon).
#pragma once

#include <cstdint>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/polygon/grid_layout.hpp"

namespace depth_polygon_nav {

/// A layout for a ring of these vertices: cells about one mean edge long, at most four per vertex.
GridLayout ringLayout(const Points2& vertices);

class IndexedRing {
 public:
  static constexpr uint32_t kNone = UINT32_MAX;

  /// Vertices are ids into `points`, which must outlive the ring and keep the coordinates of every id on it;
  /// `ring` lists the first ids in order (distinct, at least 3). `layout` must cover every point that will be
  /// on the ring. Storage of an earlier ring is reused.
  void reset(const Points2& points, const std::vector<uint32_t>& ring, const GridLayout& layout);

  size_t size() const { return size_; }
  bool contains(uint32_t v) const { return next_[v] != kNone; }
  uint32_t next(uint32_t v) const { return next_[v]; }
  uint32_t prev(uint32_t v) const { return prev_[v]; }
  /// v -> w -> (old next of v); w must not be on the ring.
  void insertAfter(uint32_t v, uint32_t w);
  /// prev(v) -> next(v).
  void erase(uint32_t v);
  /// How many edges every query tests (the long ones, and all that exceed the index's memory budget).
  size_t listedEdges() const { return long_.size(); }
  /// The coordinates of the ring's vertices in order, starting at vertex `from`.
  Points2 vertices(uint32_t from) const;

  /// The decision of segmentCrossesRing (polygon_ops.hpp) for this ring with the edges that have an end at
  /// vertex skip1 or skip2 left out: whether [p, q] touches any other edge.
  bool crosses(const Point2& p, const Point2& q, uint32_t skip1, uint32_t skip2);

 private:
  /// Files edge e (e -> next(e)) in the cells it covers, or in the list of long edges.
  void fileEdge(uint32_t e);
  void unfileEdge(uint32_t e);
  bool isLong(uint32_t e) const;

  struct Node {
    uint32_t edge;
    int32_t next;  ///< next node of the same cell, -1 at the end
  };

  const Points2* points_ = nullptr;
  GridLayout layout_;
  size_t size_ = 0;
  std::vector<uint32_t> next_, prev_;
  std::vector<int32_t> head_;  ///< per cell, first node or -1
  std::vector<Node> nodes_;
  int32_t free_ = -1;  ///< chain of unused nodes
  size_t filed_ = 0;   ///< nodes in use
  double entry_budget_ = 0.0;
  /// Edges that would cover many cells are tested by every query instead (there are few: carving shortens them).
  std::vector<uint32_t> long_, long_slot_;
  std::vector<uint32_t> seen_;  ///< per edge, the query that last tested it
  uint32_t query_ = 0;
};

}  // namespace depth_polygon_nav
