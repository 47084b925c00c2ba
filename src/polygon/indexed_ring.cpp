#include "depth_polygon_nav/polygon/indexed_ring.hpp"

#include <algorithm>

#include "depth_polygon_nav/polygon/polygon_ops.hpp"

namespace depth_polygon_nav {

namespace {
// An edge longer than this many cells is kept in the list every query tests, as long as that list stays short.
constexpr double kLongCells = 8.0;
constexpr size_t kMaxLongEdges = 64;
// Cell entries allowed per cell and vertex: beyond it (rings of many long edges) edges join the list instead,
// so memory stays linear and the guard degrades to testing them all, as the unindexed one does.
constexpr size_t kEntriesPerItem = 8;
}  // namespace

GridLayout ringLayout(const Points2& vertices) {
  if (vertices.empty()) return {};
  Point2 lo = vertices.front(), hi = lo;
  double perimeter = 0.0;
  for (size_t k = 0; k < vertices.size(); ++k) {
    lo = lo.cwiseMin(vertices[k]);
    hi = hi.cwiseMax(vertices[k]);
    perimeter += (vertices[(k + 1) % vertices.size()] - vertices[k]).norm();
  }
  const double n = static_cast<double>(vertices.size());
  return GridLayout(lo, hi, perimeter / n, 4 * vertices.size() + 16);
}

void IndexedRing::reset(const Points2& points, const std::vector<uint32_t>& ring, const GridLayout& layout) {
  points_ = &points;
  layout_ = layout;
  next_.assign(points.size(), kNone);
  prev_.assign(points.size(), kNone);
  seen_.assign(points.size(), 0);
  long_slot_.assign(points.size(), kNone);
  query_ = 0;
  head_.assign(layout_.cells(), -1);
  nodes_.clear();
  filed_ = 0;
  entry_budget_ = static_cast<double>(kEntriesPerItem * (layout_.cells() + points.size()));
  free_ = -1;
  long_.clear();
  size_ = ring.size();
  for (size_t k = 0; k < ring.size(); ++k) {
    const uint32_t v = ring[k], w = ring[(k + 1) % ring.size()];
    next_[v] = w;
    prev_[w] = v;
  }
  for (uint32_t v : ring) fileEdge(v);
}

bool IndexedRing::isLong(uint32_t e) const {
  const double limit = kLongCells * layout_.cellSize();
  return ((*points_)[next_[e]] - (*points_)[e]).squaredNorm() > limit * limit;
}

void IndexedRing::fileEdge(uint32_t e) {
  const Point2 ends[2] = {(*points_)[e], (*points_)[next_[e]]};
  const Point2 d = (ends[1] - ends[0]).cwiseAbs();
  const double cells = 3.0 * (d.x() + d.y()) / layout_.cellSize() + 9.0;  // at least what the raster visits
  if ((long_.size() < kMaxLongEdges && isLong(e)) || static_cast<double>(filed_) + cells > entry_budget_) {
    long_slot_[e] = static_cast<uint32_t>(long_.size());
    long_.push_back(e);
    return;
  }
  layout_.forCellsCovering(ends, 2, [&](size_t cell) {
    ++filed_;
    int32_t node = free_;
    if (node >= 0) {
      free_ = nodes_[static_cast<size_t>(node)].next;
    } else {
      node = static_cast<int32_t>(nodes_.size());
      nodes_.emplace_back();
    }
    nodes_[static_cast<size_t>(node)] = {e, head_[cell]};
    head_[cell] = node;
    return false;
  });
}

void IndexedRing::unfileEdge(uint32_t e) {
  if (long_slot_[e] != kNone) {
    const uint32_t slot = long_slot_[e], last = long_.back();
    long_[slot] = last;
    long_slot_[last] = slot;
    long_.pop_back();
    long_slot_[e] = kNone;
    return;
  }
  const Point2 ends[2] = {(*points_)[e], (*points_)[next_[e]]};
  layout_.forCellsCovering(ends, 2, [&](size_t cell) {
    for (int32_t* link = &head_[cell]; *link >= 0; link = &nodes_[static_cast<size_t>(*link)].next) {
      Node& node = nodes_[static_cast<size_t>(*link)];
      if (node.edge != e) continue;
      const int32_t unused = *link;
      --filed_;
      *link = node.next;
      node.next = free_;
      free_ = unused;
      break;
    }
    return false;
  });
}

void IndexedRing::insertAfter(uint32_t v, uint32_t w) {
  unfileEdge(v);
  const uint32_t u = next_[v];
  next_[v] = w;
  prev_[w] = v;
  next_[w] = u;
  prev_[u] = w;
  ++size_;
  fileEdge(v);
  fileEdge(w);
}

void IndexedRing::erase(uint32_t v) {
  const uint32_t p = prev_[v], n = next_[v];
  unfileEdge(p);
  unfileEdge(v);
  next_[p] = n;
  prev_[n] = p;
  next_[v] = prev_[v] = kNone;
  --size_;
  fileEdge(p);
}

Points2 IndexedRing::vertices(uint32_t from) const {
  Points2 out;
  out.reserve(size_);
  uint32_t v = from;
  do {
    out.push_back((*points_)[v]);
    v = next_[v];
  } while (v != from);
  return out;
}

bool IndexedRing::crosses(const Point2& p, const Point2& q, uint32_t skip1, uint32_t skip2) {
  if (++query_ == 0) {  // the stamps wrapped around: forget them all
    std::fill(seen_.begin(), seen_.end(), 0);
    query_ = 1;
  }
  const Points2& pts = *points_;
  auto touches = [&](uint32_t e) {
    const uint32_t f = next_[e];
    if (e == skip1 || e == skip2 || f == skip1 || f == skip2) return false;
    return segmentsIntersect(p, q, pts[e], pts[f]);
  };
  for (uint32_t e : long_)
    if (touches(e)) return true;
  const Point2 ends[2] = {p, q};
  return layout_.forCellsCovering(ends, 2, [&](size_t cell) {
    for (int32_t node = head_[cell]; node >= 0; node = nodes_[static_cast<size_t>(node)].next) {
      const uint32_t e = nodes_[static_cast<size_t>(node)].edge;
      if (seen_[e] == query_) continue;
      seen_[e] = query_;
      if (touches(e)) return true;
    }
    return false;
  });
}

}  // namespace depth_polygon_nav
