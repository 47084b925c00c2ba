// The rolling window's lattice and shifting, Bresenham's line, and the exact cell traversal of the
// virtual scan against distances computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "depth_polygon_nav/grid/grid_ray_cast.hpp"
#include "depth_polygon_nav/grid/rolling_grid.hpp"

using namespace depth_polygon_nav;

namespace {
GridWindow window(double res, int w, int h, Cell origin = Cell(0, 0)) {
  GridWindow g;
  g.resolution = res;
  g.width = w;
  g.height = h;
  g.origin = origin;
  return g;
}
}  // namespace

TEST(GridWindow, CellsOnTheWorldLattice) {
  const GridWindow w = window(0.05, 200, 100, Cell(-100, -50));
  EXPECT_NEAR(w.originPoint().x(), -5.0, 1e-12);
  EXPECT_NEAR(w.originPoint().y(), -2.5, 1e-12);
  EXPECT_EQ(w.cellOf(Point2(0.0, 0.0)), Cell(100, 50));
  EXPECT_EQ(w.cellOf(Point2(-0.001, 0.049)), Cell(99, 50));
  EXPECT_NEAR((w.cellCentre(Cell(100, 50)) - Point2(0.025, 0.025)).norm(), 0.0, 1e-12);
  EXPECT_FALSE(w.contains(w.cellOf(Point2(5.0, 0.0))));
  EXPECT_TRUE(w.contains(w.cellOf(Point2(4.99, -2.5))));
  EXPECT_EQ(w.originCentredOn(Point2(1.0, 1.0)), Cell(20 - 100, 20 - 50));
}

TEST(RollingGrid, MovingKeepsEveryCellAtItsWorldPlace) {
  RollingGrid<int> g(window(1.0, 5, 4), -1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) g[Cell(x, y)] = 10 * (x + g.window().origin.x()) + (y + g.window().origin.y());
  g.moveTo(Cell(2, 1));
  EXPECT_EQ(g[Cell(0, 0)], 21);  // world cell (2, 1) stayed inside
  EXPECT_EQ(g[Cell(2, 2)], 43);
  EXPECT_EQ(g[Cell(3, 0)], -1);  // world cell (5, 1) is new
  for (const Cell& to : {Cell(2, 1), Cell(-1, 2), Cell(-3, -3), Cell(0, 0), Cell(7, 0)}) {
    g.moveTo(to);
    EXPECT_EQ(g.window().origin, to);
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 5; ++x) {
        const int wx = x + to.x(), wy = y + to.y();
        const bool had_value = wx >= 0 && wx < 5 && wy >= 0 && wy < 4;  // inside the first window
        // Cells that ever left the window are forgotten: check only the ones still known.
        const int v = g[Cell(x, y)];
        if (v != -1) {
          EXPECT_TRUE(had_value);
          EXPECT_EQ(v, 10 * wx + wy) << "cell " << x << "," << y << " after moving to " << to.transpose();
        }
      }
  }
  // Far away and back: nothing survives.
  g.moveTo(Cell(100, 100));
  g.moveTo(Cell(0, 0));
  for (int v : g.data()) EXPECT_EQ(v, -1);
}

TEST(Bresenham, VisitsAContiguousLineInEveryOctant) {
  for (const Cell& to : {Cell(7, 3), Cell(3, 7), Cell(-7, 3), Cell(-3, -7), Cell(7, -3), Cell(0, 5), Cell(-5, 0),
                         Cell(4, 4), Cell(0, 0)}) {
    std::vector<Cell> cells;
    bresenham(Cell(0, 0), to, [&](const Cell& c) {
      cells.push_back(c);
      return true;
    });
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(), Cell(0, 0));
    EXPECT_EQ(cells.back(), to);
    EXPECT_EQ(cells.size(), static_cast<size_t>(std::max(std::abs(to.x()), std::abs(to.y())) + 1));
    for (size_t i = 1; i < cells.size(); ++i) EXPECT_LE((cells[i] - cells[i - 1]).cwiseAbs().maxCoeff(), 1);
    // Every cell lies within half a cell of the true line.
    for (const Cell& c : cells) {
      const double len = to.cast<double>().norm();
      if (len == 0) continue;
      const double dist = std::abs(to.x() * c.y() - to.y() * c.x()) / len;
      EXPECT_LE(dist, 0.75);
    }
  }
}

TEST(Bresenham, StopsWhenTheVisitorSaysSo) {
  int n = 0;
  bresenham(Cell(0, 0), Cell(10, 0), [&](const Cell&) { return ++n < 4; });
  EXPECT_EQ(n, 4);
}

TEST(CastRay, EntersAWallAtItsAnalyticDistance) {
  const GridWindow w = window(0.05, 200, 200, Cell(-100, -100));
  // A wall: the column of cells starting at x = 2.0.
  const int wall = w.cellOf(Point2(2.01, 0)).x();
  auto blocked = [&](const Cell& c) { return c.x() == wall; };
  const Point2 o(0.013, -0.21);
  for (double a = -1.1; a <= 1.1; a += 0.1) {  // hits inside the window
    const double t = castRay(w, o, a, 0.0, 10.0, blocked);
    EXPECT_NEAR(t, (2.0 - o.x()) / std::cos(a), 1e-9) << "bearing " << a;
  }
  // Looking away from it, or not far enough: no return.
  EXPECT_TRUE(std::isinf(castRay(w, o, M_PI, 0.0, 10.0, blocked)));
  EXPECT_TRUE(std::isinf(castRay(w, o, 0.0, 0.0, 1.9, blocked)));
  // Leaving the window: no return.
  EXPECT_TRUE(std::isinf(castRay(w, o, M_PI / 2, 0.0, 100.0, blocked)));
}

TEST(CastRay, AxisAlignedAndDiagonalRays) {
  const GridWindow w = window(0.1, 100, 100, Cell(-50, -50));
  const Cell target = w.cellOf(Point2(1.05, 1.05));  // spans [1.0, 1.1)^2
  auto blocked = [&](const Cell& c) { return c == target; };
  EXPECT_NEAR(castRay(w, Point2(0.0, 1.05), 0.0, 0.0, 5.0, blocked), 1.0, 1e-9);
  EXPECT_NEAR(castRay(w, Point2(1.05, 0.0), M_PI / 2, 0.0, 5.0, blocked), 1.0, 1e-9);
  EXPECT_NEAR(castRay(w, Point2(2.05, 1.05), M_PI, 0.0, 5.0, blocked), 0.95, 1e-9);
  EXPECT_NEAR(castRay(w, Point2(0.0, 0.0), M_PI / 4, 0.0, 5.0, blocked), std::sqrt(2.0), 1e-9);
  // Starting inside the blocked cell beyond t_min: t_min. Starting past it: nothing.
  EXPECT_NEAR(castRay(w, Point2(1.0, 1.05), 0.0, 0.02, 5.0, blocked), 0.02, 1e-12);
  EXPECT_TRUE(std::isinf(castRay(w, Point2(0.0, 1.05), 0.0, 1.2, 5.0, blocked)));
}

TEST(CastRay, TraversalVisitsEveryCellTheRayCrosses) {
  const GridWindow w = window(0.1, 50, 50, Cell(0, 0));
  std::set<std::pair<int, int>> seen;
  const Point2 o(0.37, 0.52);
  const double a = 0.7;
  castRay(w, o, a, 0.0, 3.0, [&](const Cell& c) {
    seen.insert({c.x(), c.y()});
    return false;
  });
  // Sample the ray finely: every sample's cell was visited.
  for (double t = 0; t <= 3.0; t += 0.001) {
    const Cell c = w.cellOf(o + t * Point2(std::cos(a), std::sin(a)));
    EXPECT_TRUE(seen.count({c.x(), c.y()})) << "t " << t;
  }
}
