#include "depth_polygon_nav/planning/grid_astar_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>
#include <vector>

#include "depth_polygon_nav/planning/planner_common.hpp"

namespace depth_polygon_nav {

void GridAStarPlanner::onInitialize(const ParameterSource& params) {
  resolution_ = params.get("resolution", resolution_);
  margin_ = params.get("margin", margin_);
  max_cells_ = params.get("max_cells", max_cells_);
  if (!(resolution_ > 0.0)) throw ParameterError("resolution must be > 0");
  if (!(margin_ >= 0.0)) throw ParameterError("margin must be >= 0");
  if (!(max_cells_ >= 1.0)) throw ParameterError("max_cells must be >= 1");
}

namespace {

struct Grid {
  Point2 origin;
  double h;
  int nx, ny;
  std::vector<uint8_t> occupied;
  Point2 center(int i, int j) const { return origin + h * Point2(i + 0.5, j + 0.5); }
  int index(int i, int j) const { return j * nx + i; }
};

void rasterize(Grid& g, const ObstacleField& field, double inflate) {
  for (const auto& e : field.edges()) {
    if (e.polygon < 0) continue;  // a free slot's
    const Point2 lo = e.a.cwiseMin(e.b) - Point2::Constant(inflate), hi = e.a.cwiseMax(e.b) + Point2::Constant(inflate);
    const int i0 = std::max(0, static_cast<int>(std::floor((lo.x() - g.origin.x()) / g.h)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((hi.x() - g.origin.x()) / g.h)));
    const int j0 = std::max(0, static_cast<int>(std::floor((lo.y() - g.origin.y()) / g.h)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((hi.y() - g.origin.y()) / g.h)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (pointSegmentDistance(g.center(i, j), e.a, e.b) < inflate) g.occupied[g.index(i, j)] = 1;
  }
  // Interiors: even-odd scanlines through the cell centres.
  std::vector<double> xs;
  for (const auto& poly : field.polygons()) {
    if (poly.degenerate || !poly.live()) continue;
    const auto& v = poly.vertices;
    const int j0 = std::max(0, static_cast<int>(std::floor((poly.box.min.y() - g.origin.y()) / g.h)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((poly.box.max.y() - g.origin.y()) / g.h)));
    for (int j = j0; j <= j1; ++j) {
      const double y = g.origin.y() + g.h * (j + 0.5);
      xs.clear();
      for (size_t k = 0, n = v.size(); k < n; ++k) {
        const Point2& a = v[k];
        const Point2& b = v[(k + 1) % n];
        if ((a.y() > y) != (b.y() > y)) xs.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
      }
      std::sort(xs.begin(), xs.end());
      for (size_t k = 0; k + 1 < xs.size(); k += 2) {
        const int i0 = std::max(0, static_cast<int>(std::ceil((xs[k] - g.origin.x()) / g.h - 0.5)));
        const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((xs[k + 1] - g.origin.x()) / g.h - 0.5)));
        for (int i = i0; i <= i1; ++i) g.occupied[g.index(i, j)] = 1;
      }
    }
  }
}

/// How the start or the goal joins the grid: free cells near it that it sees directly, with their distance.
using Connectors = std::vector<std::pair<int, double>>;

Connectors connectors(const Grid& g, const ObstacleField& field, const Point2& p, double radius) {
  Connectors out;
  const int ci = static_cast<int>(std::floor((p.x() - g.origin.x()) / g.h));
  const int cj = static_cast<int>(std::floor((p.y() - g.origin.y()) / g.h));
  for (int j = cj - 2; j <= cj + 2; ++j)
    for (int i = ci - 2; i <= ci + 2; ++i) {
      if (i < 0 || j < 0 || i >= g.nx || j >= g.ny || g.occupied[g.index(i, j)]) continue;
      const Point2 c = g.center(i, j);
      if (field.segmentFree(p, c, radius)) out.push_back({g.index(i, j), (c - p).norm()});
    }
  return out;
}

/// 8-connected A* over the free cells of a grid, from the cells the start joins to those the goal joins.
class CellSearch {
 public:
  CellSearch(const Grid& g, const Point2& goal, const Connectors& sources, const Connectors& targets)
      : g_(g),
        goal_(goal),
        goal_extra_(g.occupied.size(), -1.0),
        cost_(g.occupied.size(), std::numeric_limits<float>::infinity()),
        parent_(g.occupied.size(), -1),
        closed_(g.occupied.size(), 0) {
    for (const auto& [c, d] : targets) goal_extra_[c] = d;
    for (const auto& [c, d] : sources) {
      cost_[c] = static_cast<float>(d);
      open_.push({d + heuristic(c), c});
    }
  }

  /// kOk (a cell the goal joins is reached: found()), kNoPath, or kTimeout when the budget (s) since t0 ran out.
  PlanStatus run(planning::Clock::time_point t0, double budget) {
    while (!open_.empty()) {
      if ((++pops_ & 4095) == 0 && planning::secondsSince(t0) > budget) return PlanStatus::kTimeout;
      const int c = open_.top().second;
      open_.pop();
      if (closed_[c]) continue;
      closed_[c] = 1;
      if (goal_extra_[c] >= 0.0) {
        found_ = c;
        return PlanStatus::kOk;
      }
      expand(c);
    }
    return PlanStatus::kNoPath;
  }

  size_t pops() const { return pops_; }
  /// The cell centres from the start's cell to the goal's (after run() found it), start and goal included.
  Points2 cellPath(const Point2& start) const {
    Points2 pts{goal_};
    for (int c = found_; c >= 0; c = parent_[c]) pts.push_back(g_.center(c % g_.nx, c / g_.nx));
    pts.push_back(start);
    std::reverse(pts.begin(), pts.end());
    return pts;
  }

 private:
  double heuristic(int c) const { return (g_.center(c % g_.nx, c / g_.nx) - goal_).norm(); }

  void expand(int c) {
    static constexpr int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1}, kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
    const int i = c % g_.nx, j = c / g_.nx;
    for (int k = 0; k < 8; ++k) {
      const int ni = i + kDi[k], nj = j + kDj[k];
      if (ni < 0 || nj < 0 || ni >= g_.nx || nj >= g_.ny) continue;
      const int n = g_.index(ni, nj);
      if (g_.occupied[n] || closed_[n]) continue;
      const double step = (k < 4 ? 1.0 : std::sqrt(2.0)) * g_.h;
      const double ng = cost_[c] + step;
      if (ng < cost_[n]) {
        cost_[n] = static_cast<float>(ng);
        parent_[n] = c;
        open_.push({ng + (goal_extra_[n] >= 0.0 ? goal_extra_[n] : heuristic(n)), n});
      }
    }
  }

  using Item = std::pair<double, int>;
  const Grid& g_;
  const Point2 goal_;
  std::vector<double> goal_extra_;  ///< per cell: its distance to the goal when the goal joins it, else -1
  std::vector<float> cost_;
  std::vector<int> parent_;
  std::vector<uint8_t> closed_;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open_;
  size_t pops_ = 0;
  int found_ = -1;
};

/// The path through the corners of a cell path: runs of equal moves become one segment (same length).
void addCorners(const Points2& pts, double h, Path& path) {
  Points2 corners{pts.front()};
  for (size_t k = 1; k + 1 < pts.size(); ++k)
    if (std::abs(cross(corners.back(), pts[k], pts[k + 1])) > 1e-12 * h * h) corners.push_back(pts[k]);
  corners.push_back(pts.back());
  for (size_t k = 0; k + 1 < corners.size(); ++k) path.addSegment(corners[k], corners[k + 1]);
}

}  // namespace

PlanResult GridAStarPlanner::plan(const PlanRequest& req) const {
  return planning::runPlanner(req, [&](const ObstacleField& field, planning::Clock::time_point t0, PlanResult& result) {
    search(req, field, t0, result);
  });
}

void GridAStarPlanner::search(const PlanRequest& req, const ObstacleField& field,
                              std::chrono::steady_clock::time_point t0, PlanResult& result) const {
  Grid g;
  g.h = resolution_;
  const Point2 pad = Point2::Constant(margin_ + req.radius + 2.0 * g.h);
  g.origin = field.bounds().min - pad;
  const Point2 size = field.bounds().max + pad - g.origin;
  const double cells = std::ceil(size.x() / g.h) * std::ceil(size.y() / g.h);
  if (cells > max_cells_) {
    result =
        planning::makeResult(PlanStatus::kInvalidInput,
                             "grid of " + std::to_string(static_cast<long long>(cells)) + " cells exceeds max_cells");
    return;
  }
  g.nx = static_cast<int>(std::ceil(size.x() / g.h));
  g.ny = static_cast<int>(std::ceil(size.y() / g.h));
  g.occupied.assign(static_cast<size_t>(g.nx) * g.ny, 0);
  rasterize(g, field, req.radius + g.h * std::sqrt(0.5));

  result.stats["cells"] = cells;
  if (field.segmentFree(req.start, req.goal, req.radius)) {
    // Straight line is the shortest path; the grid cannot do better.
    result.status = PlanStatus::kOk;
    result.path.addSegment(req.start, req.goal);
    return;
  }
  const Connectors sources = connectors(g, field, req.start, req.radius);
  const Connectors targets = connectors(g, field, req.goal, req.radius);
  CellSearch cell_search(g, req.goal, sources, targets);
  result.status = cell_search.run(t0, req.time_budget);
  result.stats["cells_expanded"] = static_cast<double>(cell_search.pops());
  if (result.status == PlanStatus::kOk)
    addCorners(cell_search.cellPath(req.start), g.h, result.path);
  else if (result.status == PlanStatus::kNoPath)
    result.message = "no free grid path between start and goal";
  else
    result.message = "time budget exhausted";
}

}  // namespace depth_polygon_nav
