// Which obstacle points move, and how fast: the points of one sensor, frame after frame, are grouped into
// objects (occupied cells of a grid joined with their 8 neighbours), objects of a person's size are matched to
// the nearest object of the frames before, and each one's velocity is the least-squares line through its
// centroids over the last `history` seconds, kept for `history` seconds more when they slow down (someone
// turning around is slow for a moment). Bigger objects (walls, furniture rows) and slow ones are static:
// a wall's centroid moves as the robot sees more of it, a person's does not stop moving for that.
#pragma once

#include <deque>
#include <limits>
#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/common/parameters.hpp"
#include "depth_polygon_nav/tracking/moving_point.hpp"

namespace depth_polygon_nav {

struct TrackerParams {
  double cell_size = 0.1;        ///< m; points in touching cells are one object
  double max_object_size = 1.0;  ///< m, bounding-box diagonal; bigger objects are static
  double max_speed = 2.5;        ///< m/s an object may move between frames and still be the same one
  double min_speed = 0.3;        ///< m/s; slower objects count as static
  double history = 0.5;          ///< s of centroids fitted for the velocity
  double coast_time = 3.0;       ///< s a moving object that is no longer seen is predicted on
  /// Throws ParameterError naming the parameter for a non-positive or non-finite value, or a min_speed that is
  /// not below max_speed (nothing could be seen moving).
  void validate() const;
  /// Keys "tracker_cell_size", "tracker_max_object_size", "tracker_max_speed", "tracker_min_speed",
  /// "tracker_history", "tracker_coast_time" (the fields above); missing ones keep the defaults. Validated.
  static TrackerParams from(const ParameterSource& source);
};

class ObstacleTracker {
 public:
  explicit ObstacleTracker(const TrackerParams& params = {});
  /// New settings (validated: ParameterError, tracker unchanged); the tracks stay, the values apply from the
  /// next update.
  void setParams(const TrackerParams& params);
  const TrackerParams& params() const { return params_; }

  /// The velocity (m/s, world frame) of every point of `points`, seen at `time` (s, increasing); zero for
  /// points of static objects. A time earlier than the last one (a replayed bag) starts the tracks afresh.
  Points2 update(const Points2& points, double time);
  /// For each point of the last update: is it known to stand still? Points of big objects are; those of a
  /// person-sized object once it has been tracked for `history` seconds without moving, four times that after
  /// it last moved. A map that stores only
  /// these keeps no trace of someone who walks by, not even of the frames before their speed was known.
  const std::vector<bool>& settled() const { return settled_; }
  /// Moving objects of earlier frames not seen in the last one (for at most coast_time): their outline (one
  /// point per cell) carried on at their velocity to the last update's time, with that velocity.
  const MovingPoints& coasting() const { return coasting_; }
  void reset() {
    tracks_.clear();
    coasting_.clear();
  }
  size_t tracks() const { return tracks_.size(); }

 private:
  struct Track {
    std::deque<std::pair<double, Point2>> centroids;  ///< (time, centroid), oldest first
    Point2 velocity = Point2::Zero();
    double first_seen = 0.0;
    Points2 outline;                                               ///< one point per cell, as last seen
    double last_moved = -std::numeric_limits<double>::infinity();  ///< time of the last frame it moved in
  };
  struct Object;  ///< occupied cells of one frame that touch
  struct Frame;   ///< one update's objects and what became of them
  // The steps of update(), in order.
  Frame groupIntoObjects(const Points2& points) const;
  void matchTracks(Frame& frame, double time) const;
  void findPiecesOfWalkers(Frame& frame, double time) const;
  std::vector<Track> updateTracks(Frame& frame, double time);
  void addOutlines(const Frame& frame, const Points2& points, std::vector<Track>& next) const;
  void coastUnseen(const Frame& frame, double time, std::vector<Track>& next);

  bool personSized(const Object& o) const;
  /// Where t is now (at `time`), had it gone on at its velocity since it was last seen.
  static Point2 predicted(const Track& t, double time);
  /// Adds the frame's centroid of the object to t and brings its velocity up to date.
  void advance(Track& t, const Point2& centroid, double time) const;
  Point2 fitVelocity(const Track& t) const;

  TrackerParams params_;
  std::vector<Track> tracks_;
  double last_time_ = -1.0;
  std::vector<bool> settled_;
  MovingPoints coasting_;
};

}  // namespace depth_polygon_nav
