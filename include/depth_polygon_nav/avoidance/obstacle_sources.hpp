// What the sensors see, one source each (the depth camera's obstacle points, the laser scan, the virtual scan),
// without ROS: each source keeps the points of its newest frame in the fixed frame, their stamp, how long they
// count (its own timeout), and its own ObstacleTracker with the walkers it has just lost sight of (each sensor
// sees people differently). A memory source (the world model's stored points) is a map, not a sensor's frame:
// untracked, static, and it counts until the next one replaces it. One merge gives the points that still count,
// with their velocities.
#pragma once

#include <string>
#include <vector>

#include "depth_polygon_nav/tracking/obstacle_tracker.hpp"
#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/common/parameters.hpp"

namespace depth_polygon_nav {

class ObstacleSources {
 public:
  /// Sources by name, in the order merge() lists them; every tracker built from `tracker`.
  explicit ObstacleSources(std::vector<std::string> names, const TrackerParams& tracker = {});

  /// Makes `source` a memory source (see above).
  void setMemory(size_t source) { sources_.at(source).memory = true; }
  bool memory(size_t source) const { return sources_.at(source).memory; }
  /// The timeouts read from `source`: `obstacle_timeout` (s, default 1.0) for every source, `<name>_timeout`
  /// for one; infinite for a memory source, which reads none. Throws ParameterError naming the key for a value
  /// that is not > 0 and finite.
  std::vector<double> timeoutsFrom(const ParameterSource& source) const;
  /// One per source, as timeoutsFrom gives them (throws std::invalid_argument for a wrong count).
  void setTimeouts(const std::vector<double>& timeouts);
  /// New tracker settings for every source's tracker; the tracks are kept.
  void setTrackerParams(const TrackerParams& tracker);

  /// Whether a frame of `source` stamped `stamp` would be stored: not older than the newest one stored.
  bool inOrder(size_t source, double stamp) const { return stamp >= sources_.at(source).newest; }
  /// Stores a frame of `source` seen at `stamp` (s, the sensor's clock) and tracks it at `steady` (s,
  /// monotonic); the walkers its tracker still coasts are added to it. A frame out of order (older than the one
  /// stored) is refused: it would replace newer points and restart the tracks. Returns whether it was stored.
  bool store(size_t source, Points2 points, double stamp, double steady);

  struct Merged {
    Points2 points;
    Points2 velocities;  ///< one per point; zero for static ones
  };
  /// The points of every source whose frame is at most its timeout older than `now`, and of the memory sources
  /// those farther than half the tracker's max_object_size from every point the live sources see moving.
  Merged merge(double now) const;

  /// Time jumped back (a looped bag): the stored points are still where they were and count from `now`;
  /// tracks and the order of frames start afresh.
  void resetTime(double now);

  size_t size() const { return sources_.size(); }
  const std::string& name(size_t source) const { return sources_.at(source).name; }
  /// The stored points of `source` (its coasting walkers included).
  const Points2& points(size_t source) const { return sources_.at(source).points; }
  double timeout(size_t source) const { return sources_.at(source).timeout; }

 private:
  struct Source {
    std::string name;
    ObstacleTracker tracker;
    Points2 points, velocities;
    double stamp = 0.0;      ///< of the stored points; counts for the timeout
    bool stored = false;     ///< points were stored since the start or the last time jump
    double newest = -1e300;  ///< the newest stamp stored: frames before it are out of order
    double timeout = 1.0;    ///< s
    bool memory = false;
  };
  std::vector<Source> sources_;
  double max_object_size_;  ///< m, the trackers' (a person's size)
};

}  // namespace depth_polygon_nav
