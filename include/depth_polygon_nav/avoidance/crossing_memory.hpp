// Where people who crossed the robot's path walked lately. Someone crossing walks back the same way, so where they
// walked stays out of bounds for the robot to stand in for a while (motion_prediction.hpp: where a plan may end).
// Someone walking along the path (ahead of the robot, or towards it) is not remembered: the robot would never
// find a place to stop behind them. One point per cell is kept, the newest seen in it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>

#include "depth_polygon_nav/avoidance/motion_prediction.hpp"
#include "depth_polygon_nav/common/parameters.hpp"

namespace depth_polygon_nav {

struct CrossingMemoryParams {
  double cell = 0.1;               ///< m, the grid the places walked are kept in (name: crossing_cell)
  double memory = 6.0;             ///< s a place walked is remembered (name: crossing_memory)
  double along_path_cosine = 0.8;  ///< |cos| of the angle to the path above which walking is along it, not across
  /// Throws ParameterError naming the parameter: cell > 0, memory >= 0, along_path_cosine in [0, 1], all finite.
  void validate() const;
  /// crossing_cell, crossing_memory, crossing_along_path_cosine; defaults for missing ones; validated.
  static CrossingMemoryParams from(const ParameterSource& source);
};

class CrossingMemory {
 public:
  /// At most this many cells are kept (a bound on memory and on the points every plan is checked against, not a
  /// setting: 4096 cells of 0.1 m cover 41 m² of walked floor, more than a few people's lanes in 6 s). A full
  /// memory still refreshes the cells it has.
  static constexpr size_t kMaxCells = 4096;

  explicit CrossingMemory(const CrossingMemoryParams& params = {});
  /// New settings; the places kept are re-gridded to a new cell size. Throws ParameterError and keeps the old
  /// ones when `params` is invalid.
  void setParams(const CrossingMemoryParams& params);
  const CrossingMemoryParams& params() const { return params_; }

  /// Notes where each of `moving` is at `now`, unless it walks along `path_direction` (the path's direction at the
  /// robot; zero: no path, nothing noted), then forgets what is older than the memory, or stamped after `now` (the
  /// clock jumped back).
  void update(const MovingPoints& moving, const Point2& path_direction, double now);
  /// Forgets everything.
  void clear();

  /// The places remembered after the last update, one per cell.
  const Points2& points() const { return points_; }
  bool empty() const { return points_.empty(); }

 private:
  struct Place {
    Point2 point;
    double time;
  };
  /// `place` in `cell`, over what the cell had; no new cell in a full memory.
  void keep(uint64_t cell, const Place& place);
  /// Walking across `path_direction`, not along it.
  bool crosses(const MovingPoint& m, const Point2& path_direction) const;

  CrossingMemoryParams params_;
  std::unordered_map<uint64_t, Place> cells_;
  Points2 points_;
};

}  // namespace depth_polygon_nav
