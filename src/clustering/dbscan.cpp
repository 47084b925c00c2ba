#include "depth_polygon_nav/clustering/dbscan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "depth_polygon_nav/clustering/connected_components.hpp"
#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav {

double estimateDbscanEps(const Points2& points, int min_points) {
  double min_x = std::numeric_limits<double>::infinity(), max_x = -min_x, min_y = min_x, max_y = -min_x;
  size_t m = 0;
  for (const auto& p : points) {
    if (!isFinite(p)) continue;
    ++m;
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  if (m < 2) return 0.0;
  const double k = std::max(min_points, 1);
  const double lambda = (max_x - min_x) * (max_y - min_y);
  if (lambda > 0.0) return std::sqrt(lambda * k * std::tgamma(2.0) / (static_cast<double>(m) * M_PI));
  const double length = std::max(max_x - min_x, max_y - min_y);
  return length * k * std::tgamma(1.5) / (static_cast<double>(m) * std::sqrt(M_PI));
}

namespace {

// Points bucketed into square cells of side < eps / sqrt(2): any two points of one cell are closer than eps,
// and every point within eps of a cell lies in the 5 x 5 block of cells around it.
class CellGrid {
 public:
  CellGrid(const Points2& points, double eps) {
    const double side = eps / std::sqrt(2.0) * (1.0 - 1e-9);
    double min_x = std::numeric_limits<double>::infinity(), min_y = min_x, max_x = -min_x, max_y = -min_x;
    for (const auto& p : points) {
      if (!isFinite(p)) continue;
      min_x = std::min(min_x, p.x());
      min_y = std::min(min_y, p.y());
      max_x = std::max(max_x, p.x());
      max_y = std::max(max_y, p.y());
    }
    const double w = std::floor((max_x - min_x) / side) + 1.0, h = std::floor((max_y - min_y) / side) + 1.0;
    if (!(w < 2e9 && h < 2e9))
      throw InputError("DBSCAN: eps " + std::to_string(eps) + " m is too small for a point extent of " +
                       std::to_string(std::max(max_x - min_x, max_y - min_y)) + " m");
    width_ = static_cast<int64_t>(w);
    height_ = static_cast<int64_t>(h);
    min_x_ = min_x;
    min_y_ = min_y;
    side_ = side;
    // Cell borders and coordinates are rounded; the cell boxes used for pruning are widened far beyond that.
    slack_ = 1e-9 * (side + std::abs(min_x) + std::abs(min_y) + std::abs(max_x) + std::abs(max_y));

    std::vector<uint64_t> key_of;
    key_of.reserve(points.size());
    std::vector<uint32_t> finite;
    finite.reserve(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      if (!isFinite(points[i])) continue;
      const auto ix = static_cast<int64_t>((points[i].x() - min_x) / side);
      const auto iy = static_cast<int64_t>((points[i].y() - min_y) / side);
      key_of.push_back(static_cast<uint64_t>(std::min(iy, height_ - 1) * width_ + std::min(ix, width_ - 1)));
      finite.push_back(static_cast<uint32_t>(i));
    }
    const uint64_t cells = static_cast<uint64_t>(width_) * static_cast<uint64_t>(height_);
    dense_ = cells <= 4 * finite.size() + 4096;
    order_.resize(finite.size());
    if (dense_) {
      // Counting sort by cell: O(n + cells).
      std::vector<uint32_t> start(cells + 1, 0);
      for (uint64_t k : key_of) ++start[k + 1];
      for (uint64_t c = 0; c < cells; ++c) start[c + 1] += start[c];
      dense_id_.assign(cells, -1);
      keys_.reserve(finite.size());
      begin_.reserve(finite.size() + 1);
      for (uint64_t c = 0; c < cells; ++c) {
        if (start[c + 1] == start[c]) continue;
        dense_id_[c] = static_cast<int32_t>(begin_.size());
        keys_.push_back(c);
        begin_.push_back(start[c]);
      }
      std::vector<uint32_t> fill(start.begin(), start.end() - 1);
      for (size_t k = 0; k < finite.size(); ++k) order_[fill[key_of[k]]++] = finite[k];
      slot_of_key_ = std::move(start);
    } else {
      std::vector<uint32_t> idx(finite.size());
      std::iota(idx.begin(), idx.end(), 0u);
      std::sort(idx.begin(), idx.end(), [&](uint32_t a, uint32_t b) { return key_of[a] < key_of[b]; });
      for (size_t k = 0; k < idx.size(); ++k) {
        order_[k] = finite[idx[k]];
        if (k == 0 || key_of[idx[k]] != key_of[idx[k - 1]]) {
          keys_.push_back(key_of[idx[k]]);
          begin_.push_back(static_cast<uint32_t>(k));
        }
      }
    }
    begin_.push_back(static_cast<uint32_t>(order_.size()));
    locateCells();
    xs_.resize(order_.size());
    ys_.resize(order_.size());
    for (size_t k = 0; k < order_.size(); ++k) {
      xs_[k] = points[order_[k]].x();
      ys_[k] = points[order_[k]].y();
    }
  }

  size_t cellCount() const { return keys_.size(); }
  uint32_t begin(size_t c) const { return begin_[c]; }
  uint32_t end(size_t c) const { return begin_[c + 1]; }
  uint32_t original(uint32_t slot) const { return order_[slot]; }
  double x(uint32_t slot) const { return xs_[slot]; }
  double y(uint32_t slot) const { return ys_[slot]; }
  const double* xs() const { return xs_.data(); }
  const double* ys() const { return ys_.data(); }

  /// Swaps two slots (used to move core points to the front of their cell).
  void swapSlots(uint32_t a, uint32_t b) {
    std::swap(order_[a], order_[b]);
    std::swap(xs_[a], xs_[b]);
    std::swap(ys_[a], ys_[b]);
  }

  /// Calls f(neighbour cell id) for every non-empty cell in the 5 x 5 block around c, c itself excluded, row by row.
  template <class F>
  void forNeighbours(size_t c, F&& f) const {
    const int64_t ix = cell_x_[c], iy = cell_y_[c];
    for (int64_t y = std::max<int64_t>(iy - 2, 0); y <= std::min(iy + 2, height_ - 1); ++y) {
      for (int64_t x = std::max<int64_t>(ix - 2, 0); x <= std::min(ix + 2, width_ - 1); ++x) {
        if (x == ix && y == iy) continue;
        const int64_t id = lookup(static_cast<uint64_t>(y * width_ + x));
        if (id >= 0) f(static_cast<size_t>(id));
      }
    }
  }

  /// The non-empty cell at offset (dx, dy) from c, or -1.
  int64_t neighbour(size_t c, int dx, int dy) const {
    const int64_t x = cell_x_[c] + dx, y = cell_y_[c] + dy;
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return -1;
    return lookup(static_cast<uint64_t>(y * width_ + x));
  }

  /// The slots of the cells of row y from column x0 to x1 (clamped to the grid): the cells of a row follow each
  /// other in key order, so their points are one range of slots.
  std::pair<uint32_t, uint32_t> rowSlots(int64_t y, int64_t x0, int64_t x1) const {
    const auto row = static_cast<uint64_t>(y * width_);
    return {firstSlotFrom(row + static_cast<uint64_t>(std::max<int64_t>(x0, 0))),
            firstSlotFrom(row + static_cast<uint64_t>(std::min(x1, width_ - 1) + 1))};
  }
  int64_t column(size_t c) const { return cell_x_[c]; }
  int64_t row(size_t c) const { return cell_y_[c]; }
  int64_t height() const { return height_; }

  /// A lower bound of the squared distance from (px, py) to any point of cell n (0 when unsure).
  double gap2(size_t n, double px, double py) const {
    const double x0 = min_x_ + static_cast<double>(cell_x_[n]) * side_;
    const double y0 = min_y_ + static_cast<double>(cell_y_[n]) * side_;
    const double gx = std::max({x0 - px, px - (x0 + side_), 0.0}) - slack_;
    const double gy = std::max({y0 - py, py - (y0 + side_), 0.0}) - slack_;
    return (gx > 0.0 ? gx * gx : 0.0) + (gy > 0.0 ? gy * gy : 0.0);
  }

 private:
  int64_t lookup(uint64_t key) const {
    if (dense_) return dense_id_[key];
    auto it = std::lower_bound(keys_.begin(), keys_.end(), key);
    return (it != keys_.end() && *it == key) ? it - keys_.begin() : -1;
  }

  /// Each cell's column and row from its key. The keys ascend: a dense grid's rows are counted, not divided out.
  void locateCells() {
    cell_x_.resize(keys_.size());
    cell_y_.resize(keys_.size());
    const auto columns = static_cast<uint64_t>(width_);
    uint64_t row = 0, next_row = columns;
    for (size_t c = 0; c < keys_.size(); ++c) {
      if (dense_) {
        while (keys_[c] >= next_row) ++row, next_row += columns;
      } else {
        row = keys_[c] / columns;
      }
      cell_y_[c] = static_cast<int64_t>(row);
      cell_x_[c] = static_cast<int64_t>(keys_[c] - row * columns);
    }
  }

  /// The first slot of the first cell whose key is key or more (the slot count when there is none).
  uint32_t firstSlotFrom(uint64_t key) const {
    if (dense_) return slot_of_key_[key];
    return begin_[static_cast<size_t>(std::lower_bound(keys_.begin(), keys_.end(), key) - keys_.begin())];
  }

  int64_t width_ = 1, height_ = 1;
  double min_x_ = 0.0, min_y_ = 0.0, side_ = 1.0, slack_ = 0.0;
  bool dense_ = true;
  std::vector<int32_t> dense_id_;         // cell key -> cell id (dense mode)
  std::vector<uint32_t> slot_of_key_;     // cell key -> first slot of the cells from it on (dense mode)
  std::vector<uint64_t> keys_;            // cell id -> key, ascending
  std::vector<int64_t> cell_x_, cell_y_;  // cell id -> column, row
  std::vector<uint32_t> begin_;           // cell id -> first slot; one extra entry at the end
  std::vector<uint32_t> order_;           // slot -> input index
  std::vector<double> xs_, ys_;           // slot -> coordinates (cell-contiguous for cache locality)
};

// The 12 cells of the 5 x 5 block around a cell that come after it in row-major order, nearest first: each pair
// of cells once.
constexpr int kForward[12][2] = {{1, 0}, {0, 1}, {-1, 1}, {1, 1}, {2, 0},  {-2, 1},
                                 {2, 1}, {0, 2}, {-1, 2}, {1, 2}, {-2, 2}, {2, 2}};

// Slots [grid.begin(c), end[c]) of each cell c hold its core points (findCorePoints moves them to the front).
struct CoreSlots {
  std::vector<uint32_t> end;
  bool any(const CellGrid& grid, size_t c) const { return end[c] != grid.begin(c); }
};

// The points around a cell c as ranges of slots: its 5 x 5 block without c, one range per row (the row of c in
// two, left and right of c), its own row first, then the nearer rows.
struct BlockSlots {
  std::pair<uint32_t, uint32_t> ranges[6];
  int count = 0;
  uint32_t points = 0;  ///< in all the ranges

  BlockSlots(const CellGrid& grid, size_t c) {
    const int64_t ix = grid.column(c), iy = grid.row(c);
    for (int64_t dy : {0, -1, 1, -2, 2}) {
      const int64_t y = iy + dy;
      if (y < 0 || y >= grid.height()) continue;
      const auto [from, to] = grid.rowSlots(y, ix - 2, ix + 2);
      if (dy == 0) {
        add(from, grid.begin(c));
        add(grid.end(c), to);
      } else {
        add(from, to);
      }
    }
  }
  void add(uint32_t from, uint32_t to) {
    if (from == to) return;
    ranges[count++] = {from, to};
    points += to - from;
  }
};

// How many of the n points at (xs, ys) are closer to (px, py) than sqrt(eps2). Two at a time with SSE2 (every
// x86-64 has it): the same operations in the same order as the scalar loop, so the same answer.
uint32_t countCloser(const double* xs, const double* ys, uint32_t n, double px, double py, double eps2) {
  uint32_t t = 0;
  uint64_t count = 0;
#if defined(__SSE2__)
  const __m128d qx = _mm_set1_pd(px), qy = _mm_set1_pd(py), r2 = _mm_set1_pd(eps2);
  __m128i lanes = _mm_setzero_si128();
  for (; t + 2 <= n; t += 2) {
    const __m128d dx = _mm_sub_pd(_mm_loadu_pd(xs + t), qx), dy = _mm_sub_pd(_mm_loadu_pd(ys + t), qy);
    const __m128d d2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
    lanes = _mm_sub_epi64(lanes, _mm_castpd_si128(_mm_cmplt_pd(d2, r2)));  // a true lane is all ones: -1
  }
  alignas(16) uint64_t both[2];
  _mm_store_si128(reinterpret_cast<__m128i*>(both), lanes);
  count = both[0] + both[1];
#endif
  for (; t < n; ++t) {
    const double dx = xs[t] - px, dy = ys[t] - py;
    count += dx * dx + dy * dy < eps2 ? 1 : 0;
  }
  return static_cast<uint32_t>(count);
}

// Does the point at (px, py) have more than `need` points closer than eps (itself and the `own` others of its
// cell included)? Counts the block's points row by row until it has enough; a cell out of reach has none closer.
bool isCore(const CellGrid& grid, const BlockSlots& block, uint32_t own, double px, double py, double eps2,
            uint32_t need) {
  uint32_t count = own;
  for (int r = 0; r < block.count; ++r) {
    const auto [from, to] = block.ranges[r];
    count += countCloser(grid.xs() + from, grid.ys() + from, to - from, px, py, eps2);
    if (count > need) return true;
  }
  return false;
}

// 1. Core points. A cell holding more than N_min points is all core (its points are mutual neighbours); one
// whose whole 5 x 5 block holds no more has none. Otherwise each point counts its neighbours.
CoreSlots findCorePoints(CellGrid& grid, double eps2, uint32_t need) {
  CoreSlots core{std::vector<uint32_t>(grid.cellCount())};
  for (size_t c = 0; c < grid.cellCount(); ++c) {
    const uint32_t b = grid.begin(c), e = grid.end(c), own = e - b;
    if (own > need) {
      core.end[c] = e;
      continue;
    }
    const BlockSlots block(grid, c);
    uint32_t next_core = b;
    for (uint32_t s = b; s < e && own + block.points > need; ++s)
      if (isCore(grid, block, own, grid.x(s), grid.y(s), eps2, need)) grid.swapSlots(s, next_core++);
    core.end[c] = next_core;
  }
  return core;
}

// Is some core point of cell c closer than eps to some core point of cell n?
bool coreCellsTouch(const CellGrid& grid, const CoreSlots& core, size_t c, size_t n, double eps2) {
  for (uint32_t s = grid.begin(c); s < core.end[c]; ++s) {
    const double px = grid.x(s), py = grid.y(s);
    if (grid.gap2(n, px, py) >= eps2) continue;
    for (uint32_t t = grid.begin(n); t < core.end[n]; ++t) {
      const double dx = grid.x(t) - px, dy = grid.y(t) - py;
      if (dx * dx + dy * dy < eps2) return true;
    }
  }
  return false;
}

// 2. Clusters of core cells: two cells join when some pair of their core points is closer than eps.
DisjointSets joinCoreCells(const CellGrid& grid, const CoreSlots& core, double eps2) {
  DisjointSets sets(grid.cellCount());
  for (size_t c = 0; c < grid.cellCount(); ++c) {
    if (!core.any(grid, c)) continue;
    for (const auto& offset : kForward) {
      const int64_t id = grid.neighbour(c, offset[0], offset[1]);
      if (id < 0) continue;
      const auto n = static_cast<size_t>(id);
      if (!core.any(grid, n) || sets.find(static_cast<uint32_t>(c)) == sets.find(static_cast<uint32_t>(n))) continue;
      if (coreCellsTouch(grid, core, c, n, eps2)) sets.unite(static_cast<uint32_t>(c), static_cast<uint32_t>(n));
    }
  }
  return sets;
}

// 3. Labels: clusters numbered by their first core point in input order; -1 for a cell without core points.
std::vector<int> numberClusters(const CellGrid& grid, const CoreSlots& core, DisjointSets& sets) {
  std::vector<uint32_t> first_input(grid.cellCount(), kNoRank);
  for (size_t c = 0; c < grid.cellCount(); ++c)
    for (uint32_t s = grid.begin(c); s < core.end[c]; ++s) first_input[c] = std::min(first_input[c], grid.original(s));
  return componentLabels(sets, first_input);
}

// The cluster of the core point nearest to the border point in `slot` of cell c (closer than eps), or -1.
int nearestCoreLabel(const CellGrid& grid, const CoreSlots& core, const std::vector<int>& cell_label, size_t c,
                     uint32_t slot, double eps2) {
  double best = eps2;
  int label = -1;
  auto consider = [&](size_t n) {
    if (!core.any(grid, n) || grid.gap2(n, grid.x(slot), grid.y(slot)) >= best) return;
    for (uint32_t t = grid.begin(n); t < core.end[n]; ++t) {
      const double dx = grid.x(t) - grid.x(slot), dy = grid.y(t) - grid.y(slot);
      const double d2 = dx * dx + dy * dy;
      if (d2 < best) {
        best = d2;
        label = cell_label[n];
      }
    }
  };
  consider(c);
  grid.forNeighbours(c, consider);
  return label;
}

}  // namespace

ClusteringResult dbscan(const Points2& points, double eps, int min_points) {
  ClusteringResult result;
  result.eps = eps;
  result.labels.assign(points.size(), -1);
  if (!(eps > 0.0) || !std::isfinite(eps))
    throw InputError("DBSCAN: eps must be a finite value > 0, got " + std::to_string(eps));
  if (min_points < 0) throw InputError("DBSCAN: min_points must be >= 0, got " + std::to_string(min_points));
  if (std::none_of(points.begin(), points.end(), [](const Point2& p) { return isFinite(p); })) return result;

  CellGrid grid(points, eps);
  const double eps2 = eps * eps;
  // Core: more than N_min points in N_eps(p).
  const CoreSlots core = findCorePoints(grid, eps2, static_cast<uint32_t>(min_points));
  DisjointSets sets = joinCoreCells(grid, core, eps2);
  const std::vector<int> cell_label = numberClusters(grid, core, sets);
  result.clusters = 1 + *std::max_element(cell_label.begin(), cell_label.end());

  // 4. Core points take their cell's cluster; border points the cluster of their nearest core point.
  for (size_t c = 0; c < grid.cellCount(); ++c) {
    for (uint32_t s = grid.begin(c); s < core.end[c]; ++s) result.labels[grid.original(s)] = cell_label[c];
    for (uint32_t s = core.end[c]; s < grid.end(c); ++s)
      result.labels[grid.original(s)] = nearestCoreLabel(grid, core, cell_label, c, s, eps2);
  }
  return result;
}

void DbscanClustering::onInitialize(const ParameterSource& params) {
  eps_ = params.get("eps", 0.0);
  min_points_ = params.get("min_points", 10);
  min_eps_ = params.get("min_eps", 0.001);
  if (!std::isfinite(eps_) || eps_ < 0.0)
    throw ParameterError("parameter 'eps' must be >= 0 (0 = estimate), got " + std::to_string(eps_));
  if (min_points_ < 0) throw ParameterError("parameter 'min_points' must be >= 0, got " + std::to_string(min_points_));
  if (!std::isfinite(min_eps_) || min_eps_ <= 0.0)
    throw ParameterError("parameter 'min_eps' must be > 0, got " + std::to_string(min_eps_));
}

ClusteringResult DbscanClustering::cluster(const Points2& points) const {
  const double eps = eps_ > 0.0 ? eps_ : std::max(estimateDbscanEps(points, min_points_), min_eps_);
  return dbscan(points, eps, min_points_);
}

}  // namespace depth_polygon_nav
