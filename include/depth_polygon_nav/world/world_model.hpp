// The world model of thesis 3.1.6: the 2D obstacle points of many depth frames, accumulated in the world
// frame. Two update modes:
//   AWR  adds every frame's points without removing any (the thesis's first, simple method);
//   FRA  forgets the stored points inside the frame's view footprint that the frame does not confirm, so
//        obstacles that moved away are forgotten while points hidden behind a nearer obstacle are kept.
//        With decay_time > 0 a point in view goes only when nothing confirmed it for that long (a flicker of
//        the sensor does not erase it). forget() does the same for other sensed free space, e.g. the area a
//        laser's beams crossed before their hits (laserFreeSpace()).
// Memory and time stay bounded: points are deduplicated on a fine grid (one point per cell, the first one
// wins), points farther than a window radius from the robot are dropped, and a hard cap drops the farthest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "depth_polygon_nav/perception/depth_projection.hpp"
#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/common/parameters.hpp"
#include "depth_polygon_nav/grid/planar_scan.hpp"

namespace depth_polygon_nav {

enum class WorldUpdateMode { kAWR, kFRA };

/// "AWR" / "FRA" (case-insensitive); throws ParameterError naming the value otherwise.
WorldUpdateMode worldUpdateModeFromString(const std::string& s);
const char* toString(WorldUpdateMode mode);

/// The free space a planar laser scan saw, as a footprint: each beam is free from range_min to `margin`
/// short of its hit (a beam without a hit, inf or beyond range_max, to range_max); NaN and too-short beams
/// saw nothing. `origin`/`yaw`: the laser in the world frame; `angle_min`, `angle_increment` (> 0 or < 0) as
/// in sensor_msgs/LaserScan. Throws InputError on a zero increment or non-finite pose.
ViewFootprint laserFreeSpace(const Point2& origin, double yaw, double angle_min, double angle_increment,
                             const std::vector<float>& ranges, double range_min, double range_max, double margin);
/// The same for a scan as the grids read it, from a sensor frame placed by `pose` (upside down: its angles
/// turn clockwise in the world).
ViewFootprint laserFreeSpace(const PlanarScan& scan, const ScanPose& pose, double margin);

/// Throws InputError naming the problem when the footprint's arrays differ in length, a value is not finite
/// or the bearings do not increase; footprints from messages and files pass through this.
void checkFootprint(const ViewFootprint& footprint);

struct WorldModelParams {
  WorldUpdateMode mode = WorldUpdateMode::kFRA;
  double resolution = 0.01;     ///< m, dedup grid cell size; 0 disables dedup (every point is kept)
  double window_radius = 10.0;  ///< m around the robot; points beyond are dropped; 0 disables the window
  size_t max_points = 200000;   ///< hard cap; when exceeded the points farthest from the robot go first
  /// s; a stored point inside sensed free space goes once nothing confirmed it for longer than this.
  /// 0: at once, unless the same frame confirms it.
  double decay_time = 0.0;
  void validate() const;  ///< throws ParameterError naming the bad field
  /// Keys "mode", "resolution", "window_radius", "max_points", "decay_time"; missing ones keep the defaults.
  /// Validated.
  static WorldModelParams from(const ParameterSource& source);
};

/// What one update() did. removed_* count stored points; the rest count the frame's input points.
struct WorldUpdateStats {
  size_t input = 0;                   ///< points handed to update()
  size_t invalid = 0;                 ///< of those, NaN or infinite: dropped
  size_t outside_window = 0;          ///< of those, beyond the window: not added
  size_t deduplicated = 0;            ///< of those, in an occupied grid cell: not added
  size_t added = 0;                   ///< of those, stored
  size_t removed_in_view = 0;         ///< stored points inside the footprint, not confirmed (FRA only)
  size_t removed_outside_window = 0;  ///< stored points the robot moved away from
  size_t removed_over_capacity = 0;   ///< stored points dropped to respect max_points
  size_t total = 0;                   ///< stored points after the update
};

class WorldModel {
 public:
  /// Throws ParameterError when the parameters are invalid.
  explicit WorldModel(const WorldModelParams& params = {});

  /// One frame: `points` in the world frame, the frame's view footprint (may be empty: nothing is
  /// removed, which is the only sensible FRA answer without one), the robot's position for the window,
  /// the frame's time (s; confirms the stored points the frame sees again, for decay_time).
  WorldUpdateStats update(const Points2& points, const ViewFootprint& footprint, const Point2& robot_xy,
                          double time = 0.0);
  /// Sensed free space at `time` (s): removes the stored points inside it that nothing confirmed for longer
  /// than decay_time (in either mode; the caller decides whether a sensor may clear). Returns how many.
  size_t forget(const ViewFootprint& free_space, double time);

  /// Replaces every stored point with `points` (non-finite ones dropped, duplicates merged on the grid,
  /// beyond max_points the ones farthest from the last robot position given to update() dropped).
  /// Strong guarantee: on an exception the model is unchanged. Returns the number stored.
  size_t replace(const Points2& points);
  void clear();
  /// New settings (validated: ParameterError, model unchanged). The stored points stay; only a new
  /// resolution re-bins them onto the new grid (points sharing a new cell merge, the first one wins). The
  /// window and max_points apply from the next update().
  void setParams(const WorldModelParams& params);

  /// The stored points, in no particular order.
  const Points2& points() const { return points_; }
  size_t size() const { return points_.size(); }
  const WorldModelParams& params() const { return params_; }
  /// Incremented by every change of the stored points (so consumers can skip unchanged worlds).
  uint64_t revision() const { return revision_; }

 private:
  using CellKey = uint64_t;
  CellKey cellOf(const Point2& p) const;
  bool dedup() const { return params_.resolution > 0.0; }
  struct LastCell {  // the cell of the previous point handed to insert(), which is surely taken
    CellKey key = 0;
    bool valid = false;
  };
  /// Adds p unless its cell is taken; returns whether it was stored.
  bool insert(const Point2& p, double time, LastCell& last);
  /// Removes the point at index i by moving the last one into its slot.
  void removeAt(size_t i);
  /// Removes the points inside `area` last confirmed before `older_than`; counts them.
  size_t removeInside(const ViewFootprint& area, double older_than);
  size_t enforceCapacity(const Point2& robot_xy);

  WorldModelParams params_;
  Points2 points_;
  std::vector<double> confirmed_;  ///< time points_[i] was last seen
  std::vector<CellKey> keys_;      ///< cell of points_[i] (empty when dedup is off)
  struct CellHash {                // keys pack two cell indices (packCell); mixed, neighbours spread over buckets
    size_t operator()(CellKey k) const {
      k ^= k >> 33;
      k *= 0xff51afd7ed558ccdULL;
      k ^= k >> 33;
      return static_cast<size_t>(k);
    }
  };
  std::unordered_map<CellKey, uint32_t, CellHash> cells_;  ///< cell -> index into points_
  Point2 last_robot_{0, 0};
  double last_time_ = 0.0;
  uint64_t revision_ = 0;
};

}  // namespace depth_polygon_nav
