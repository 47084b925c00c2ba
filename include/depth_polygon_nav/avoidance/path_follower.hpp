// Pure-pursuit follower of line/arc paths for a differential-drive robot (thesis 4.4.5: the robot drives the
// precomputed path while the Kinect keeps looking). The path is tracked by arc length: the robot's progress
// is the nearest path point, searched a little ahead of the previous one so a path that passes near itself
// is not cut short; the steering target lies `lookahead` metres of path further on, nearer on a tight arc.
#pragma once

#include <vector>

#include "depth_polygon_nav/common/geometry.hpp"
#include "depth_polygon_nav/common/parameters.hpp"
#include "depth_polygon_nav/planning/path.hpp"

namespace depth_polygon_nav {

/// Position and heading in the plane (world frame, yaw counter-clockwise from +x).
struct PlanarPose {
  Point2 position = Point2::Zero();
  double yaw = 0.0;
};

/// Body-frame command of a differential drive: forward speed (m/s) and turn rate (rad/s, ccw positive).
struct VelocityCommand {
  double linear = 0.0;
  double angular = 0.0;
};

struct FollowerParams {
  double lookahead = 0.4;  ///< m of path ahead of the progress point to steer at (at most)
  /// m the path between the progress point and the steering target may bend away from the straight line
  /// between them: on a tighter arc the target comes nearer, so the robot does not cut inside the arc, towards
  /// what the path bends round
  double corner_cut = 0.02;
  double max_linear = 0.4;             ///< m/s
  double max_angular = 1.2;            ///< rad/s
  double max_linear_accel = 1.0;       ///< m/s^2, also the braking deceleration towards the goal
  double max_angular_accel = 3.0;      ///< rad/s^2
  double goal_tolerance = 0.1;         ///< m from the path's end counts as arrived (name: xy_goal_tolerance)
  double rotate_in_place_angle = 1.0;  ///< rad; a steering target further off the heading turns on the spot
  double sample_spacing = 0.02;        ///< m between the path points the follower tracks
  double search_window = 1.0;          ///< m of path ahead of the last progress searched for the nearest point
  /// Throws ParameterError naming the field for a non-positive or non-finite value.
  void validate() const;
  /// Settings by the fields' names ("lookahead", "max_linear", ...; goal_tolerance is "xy_goal_tolerance" as in
  /// move_base, the older "goal_tolerance" still read), defaults for missing ones; validated.
  static FollowerParams from(const ParameterSource& source);
};

/// The path as points with their arc length from the start (chords of arcs at `spacing`).
class SampledPath {
 public:
  SampledPath() = default;
  SampledPath(const Path& path, double spacing);
  bool empty() const { return points_.empty(); }
  double length() const { return s_.empty() ? 0.0 : s_.back(); }
  /// The point at arc length s, clamped to [0, length].
  Point2 at(double s) const;
  /// Arc length of the path point nearest to p among those with arc length in [from, to].
  double nearest(const Point2& p, double from, double to) const;
  /// The path between arc lengths [from, to] as a polyline (both ends interpolated).
  Points2 slice(double from, double to) const;

 private:
  size_t indexAt(double s) const;  ///< last sample with s_[i] <= s
  Points2 points_;
  std::vector<double> s_;
};

class PathFollower {
 public:
  explicit PathFollower(const FollowerParams& params = {});

  /// Follows `path` from its point nearest to the robot; the last command is kept so speeds stay smooth.
  void setPath(const Path& path);
  void clearPath();
  /// New limits for the next update, keeping the path, the progress and the last command (live tuning).
  /// Throws ParameterError and keeps the old ones when `params` is invalid.
  void setParams(const FollowerParams& params);
  bool hasPath() const { return !track_.empty(); }
  const Path& path() const { return path_; }
  const SampledPath& track() const { return track_; }

  /// Places the robot at `pose` on the path (progress(), goalReached()) without commanding it: a check of the
  /// path ahead comes first, and a stop brakes from the last command, not from one this step has raised.
  /// False without a path or with a non-finite pose (nothing placed).
  bool locate(const PlanarPose& pose);
  /// locate(), then the command for the robot at `pose`, `dt` seconds after the previous one (speed and
  /// acceleration limited). Zero once the goal is reached or without a path.
  VelocityCommand update(const PlanarPose& pose, double dt);
  /// Turns on the spot by `yaw_error` (rad, ccw positive) within the limits, slowing so it stops on the heading.
  VelocityCommand turnBy(double yaw_error, double dt);
  /// Brakes towards standstill within the acceleration limits (the path and progress are kept).
  VelocityCommand brake(double dt);
  /// Sets the remembered command to zero (e.g. after the robot was stopped from outside).
  void resetCommand() { last_ = VelocityCommand{}; }

  bool goalReached() const { return goal_reached_; }
  /// Arc length of the robot's progress point along the path.
  double progress() const { return progress_; }
  const VelocityCommand& lastCommand() const { return last_; }
  const FollowerParams& params() const { return params_; }

 private:
  VelocityCommand limited(const VelocityCommand& wanted, double dt);
  /// Path length from the progress point to the steering target: lookahead, or less where the path bends.
  double steeringDistance() const;
  /// Whether the path between arc lengths s and s + l stays within corner_cut of its chord.
  bool followsChord(double s, double l) const;

  FollowerParams params_;
  Path path_;
  SampledPath track_;
  double progress_ = 0.0;
  bool located_ = false;  ///< false until the first update placed the robot on a new path
  bool goal_reached_ = false;
  VelocityCommand last_;
};

}  // namespace depth_polygon_nav
