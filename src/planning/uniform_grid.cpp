#include "depth_polygon_nav/planning/uniform_grid.hpp"

#include <algorithm>
#include <cmath>

namespace depth_polygon_nav {

double boxGap(const Box2& a, const Box2& b) {
  const double dx = std::max({0.0, b.min.x() - a.max.x(), a.min.x() - b.max.x()});
  const double dy = std::max({0.0, b.min.y() - a.max.y(), a.min.y() - b.max.y()});
  return std::sqrt(dx * dx + dy * dy);  // coordinates are bounded (kMaxCoordinate): no overflow
}

double pointBoxDistance(const Point2& p, const Box2& b) { return boxGap(Box2{p, p}, b); }

UniformGrid::UniformGrid(const Box2& area, double cell) : area_(area), reach_(area), cell_(cell) {
  const Point2 size = area.max - area.min;
  nx_ = std::max(1, static_cast<int>(std::ceil(size.x() / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(size.y() / cell_)));
  area_.max = area_.min + cell_ * Point2(nx_, ny_);
  reach_ = area_;
  cells_.assign(static_cast<size_t>(nx_) * ny_, Cell{});
}

Box2 UniformGrid::cellReach(int i, int j) const {
  Box2 b{area_.min + cell_ * Point2(i, j), area_.min + cell_ * Point2(i + 1, j + 1)};
  if (i == 0) b.min.x() = reach_.min.x();
  if (j == 0) b.min.y() = reach_.min.y();
  if (i == nx_ - 1) b.max.x() = reach_.max.x();
  if (j == ny_ - 1) b.max.y() = reach_.max.y();
  return b;
}

void UniformGrid::assign(const std::vector<Box2>& boxes) {
  // Two passes: count, then fill, with a little room in every used cell for later inserts.
  std::vector<int> count(cells_.size(), 0);
  for (const Box2& b : boxes)
    if (b.valid()) {
      reach_.extend(b);
      forCells(b, [&](int i, int j) { ++count[index(i, j)]; });
    }
  size_t total = 0;
  for (size_t c = 0; c < cells_.size(); ++c) {
    const int cap = count[c] == 0 ? 0 : count[c] + 2;
    cells_[c] = Cell{static_cast<int>(total), 0, cap};
    total += cap;
  }
  pool_.assign(total, 0);
  unused_ = 0;
  for (size_t k = 0; k < boxes.size(); ++k)
    if (boxes[k].valid()) forCells(boxes[k], [&](int i, int j) { push(index(i, j), static_cast<int>(k)); });
}

void UniformGrid::push(int c, int id) {
  Cell& cell = cells_[c];
  if (cell.size == cell.cap) {
    // The cell moves to the end of the pool with twice the room; its old room is left unused.
    const int cap = std::max(4, 2 * cell.cap);
    const size_t start = pool_.size();
    pool_.resize(start + cap);
    std::copy(pool_.begin() + cell.start, pool_.begin() + cell.start + cell.size, pool_.begin() + start);
    unused_ += cell.cap;
    cell.start = static_cast<int>(start);
    cell.cap = cap;
  }
  pool_[cell.start + cell.size++] = id;
}

void UniformGrid::insert(int id, const Box2& box) {
  reach_.extend(box);
  forCells(box, [&](int i, int j) { push(index(i, j), id); });
  if (unused_ > pool_.size() / 2 && pool_.size() > 1024) compact();
}

void UniformGrid::erase(int id, const Box2& box) {
  forCells(box, [&](int i, int j) {
    Cell& cell = cells_[index(i, j)];
    int* first = pool_.data() + cell.start;
    int* last = first + cell.size;
    int* it = std::find(first, last, id);
    if (it == last) return;
    *it = *(last - 1);
    --cell.size;
  });
}

void UniformGrid::compact() {
  std::vector<int> pool;
  pool.reserve(pool_.size() - unused_);
  for (Cell& cell : cells_) {
    const int start = static_cast<int>(pool.size());
    pool.insert(pool.end(), pool_.begin() + cell.start, pool_.begin() + cell.start + cell.size);
    cell.cap = cell.size == 0 ? 0 : cell.size + 2;
    pool.resize(start + cell.cap);
    cell.start = start;
  }
  pool_ = std::move(pool);
  unused_ = 0;
}

}  // namespace depth_polygon_nav
