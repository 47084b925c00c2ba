// Occupancy of a rolling grid window as log-odds per cell, the usual Bayesian update of an occupancy grid:
// each observation adds log(p / (1 - p)) of its sensor model, clamped so that a cell can change its mind.
// States use the nav_msgs/OccupancyGrid convention: -1 unknown, 0 free, 100 occupied.
#pragma once

#include <cstdint>

#include "depth_polygon_nav/grid/rolling_grid.hpp"

namespace depth_polygon_nav {

enum CellState : int8_t { kCellUnknown = -1, kCellFree = 0, kCellOccupied = 100 };

struct LogOddsParams {
  double p_hit = 0.7;       ///< probability of occupancy after one obstacle observation of a cell
  double p_miss = 0.4;      ///< after one free observation
  double p_min = 0.12;      ///< clamping: a cell never gets more certain than this...
  double p_max = 0.97;      ///< ...or this, so it follows a changing world
  double p_occupied = 0.6;  ///< above: occupied
  double p_free = 0.45;     ///< below: free; in between (and never observed): unknown
  /// Throws InputError (camera_model.hpp) naming the value when a probability is outside (0, 1) or the
  /// order p_min < p_miss < 0.5 < p_hit < p_max, p_min <= p_free <= p_occupied <= p_max does not hold.
  void validate() const;
};

double logOdds(double p);

class OccupancyGrid2D {
 public:
  OccupancyGrid2D(const GridWindow& window, const LogOddsParams& params = {});

  const GridWindow& window() const { return cells_.window(); }
  const LogOddsParams& params() const { return params_; }
  void moveTo(const Cell& origin) { cells_.moveTo(origin); }
  void reset() { cells_.reset(); }

  void hit(const Cell& c) { update(c, hit_); }    ///< one obstacle observation; c must be inside
  void miss(const Cell& c) { update(c, miss_); }  ///< one free observation; c must be inside
  float logOddsAt(const Cell& c) const { return cells_[c]; }
  CellState state(const Cell& c) const { return stateOf(cells_[c]); }
  bool occupied(const Cell& c) const { return cells_[c] > occupied_; }
  /// Every cell's state, row-major (nav_msgs/OccupancyGrid data order).
  void states(std::vector<int8_t>& out) const;

 private:
  void update(const Cell& c, float delta) {
    float& v = cells_[c];
    v = std::min(max_, std::max(min_, v + delta));
  }
  CellState stateOf(float v) const { return v > occupied_ ? kCellOccupied : v < free_ ? kCellFree : kCellUnknown; }

  LogOddsParams params_;
  float hit_, miss_, min_, max_, occupied_, free_;
  RollingGrid<float> cells_;
};

}  // namespace depth_polygon_nav
