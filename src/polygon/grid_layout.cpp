#include "depth_polygon_nav/polygon/grid_layout.hpp"

namespace depth_polygon_nav {

GridLayout::GridLayout(const Point2& lo, const Point2& hi, double cell, size_t max_cells) {
  const Point2 extent = hi - lo;
  if (!isFinite(lo) || !isFinite(extent) || !(extent.minCoeff() >= 0.0) || !(cell > 0.0) || !std::isfinite(cell))
    return;  // one cell
  lo_x_ = lo.x();
  lo_y_ = lo.y();
  const double budget = static_cast<double>(std::max<size_t>(max_cells, 1));
  // A side of at least extent / budget keeps each count below budget + 1 before the product is checked.
  cell_ = std::max({cell, extent.maxCoeff() / budget, 1e-300});
  for (;;) {
    const double w = std::floor(extent.x() / cell_) + 1.0, h = std::floor(extent.y() / cell_) + 1.0;
    if (w * h <= budget) {
      width_ = static_cast<int64_t>(w);
      height_ = static_cast<int64_t>(h);
      break;
    }
    cell_ *= 1.25;
  }
  margin_ = 1e-9 * (cell_ + lo.cwiseAbs().maxCoeff() + hi.cwiseAbs().maxCoeff());
}

}  // namespace depth_polygon_nav
