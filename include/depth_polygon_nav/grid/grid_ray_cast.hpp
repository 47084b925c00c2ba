// Walking a grid along a ray: Bresenham's line between two cells (what the laser update clears, as the
// usual occupancy-grid ray tracing does) and an exact cell traversal (Amanatides & Woo) that returns the
// distance at which a ray enters the first blocking cell (the virtual scan).
#pragma once

#include <cmath>
#include <cstdlib>
#include <limits>

#include "depth_polygon_nav/grid/rolling_grid.hpp"

namespace depth_polygon_nav {

/// Calls visit(cell) for every cell of Bresenham's line from `from` to `to`, both included, in order;
/// stops early when visit returns false.
template <class Visit>
void bresenham(const Cell& from, const Cell& to, Visit&& visit) {
  int x = from.x(), y = from.y();
  const int dx = std::abs(to.x() - x), dy = -std::abs(to.y() - y);
  const int sx = x < to.x() ? 1 : -1, sy = y < to.y() ? 1 : -1;
  int err = dx + dy;
  while (true) {
    if (!visit(Cell(x, y))) return;
    if (x == to.x() && y == to.y()) return;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
}

/// Follows the ray origin + t * (cos bearing, sin bearing) for t in [t_min, t_max] through every cell of
/// `window` it crosses and returns the t at which it enters the first cell where blocked(cell) is true
/// (t_min when it starts in one), or +inf when none is met before t_max or the ray leaves the window.
template <class Blocked>
double castRay(const GridWindow& window, const Point2& origin, double bearing, double t_min, double t_max,
               Blocked&& blocked) {
  const double inf = std::numeric_limits<double>::infinity();
  const Point2 d(std::cos(bearing), std::sin(bearing));
  // Work in cell units relative to the window's lower-left corner.
  const Point2 p = (origin + t_min * d - window.originPoint()) / window.resolution;
  Cell c(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
  const int step_x = d.x() > 0 ? 1 : -1, step_y = d.y() > 0 ? 1 : -1;
  const double res = window.resolution;
  // t (metres from origin) at which the ray crosses the next vertical / horizontal cell boundary.
  const double dt_x = std::abs(d.x()) > 1e-12 ? res / std::abs(d.x()) : inf;
  const double dt_y = std::abs(d.y()) > 1e-12 ? res / std::abs(d.y()) : inf;
  double next_x =
      dt_x == inf ? inf : t_min + ((step_x > 0 ? c.x() + 1 - p.x() : p.x() - c.x()) * res) / std::abs(d.x());
  double next_y =
      dt_y == inf ? inf : t_min + ((step_y > 0 ? c.y() + 1 - p.y() : p.y() - c.y()) * res) / std::abs(d.y());
  double t = t_min;
  while (t <= t_max) {
    if (!window.contains(c)) return inf;
    if (blocked(c)) return t;
    if (next_x < next_y) {
      t = next_x;
      next_x += dt_x;
      c.x() += step_x;
    } else {
      t = next_y;
      next_y += dt_y;
      c.y() += step_y;
    }
  }
  return inf;
}

}  // namespace depth_polygon_nav
