// Will the robot meet someone who walks? Each moving obstacle point is carried on at its velocity, the robot
// along its path under a speed plan (drive on for a while, then brake to a standstill within the limits), and
// the first time the two come closer than a clearance (growing with the time ahead, as the prediction gets
// worse) is the conflict. The supervisor weighs three plans with it: brake now, drive one more control step and
// then brake (the robot can still stop clear: go on), and drive on (get out of someone's way).
// Nobody walks through a wall: someone heading for a static obstacle is predicted to turn around in front of it
// and come back, so the robot does not step into a corridor that its walker is about to walk back along.
#pragma once

#include <limits>
#include <vector>

#include "depth_polygon_nav/avoidance/path_follower.hpp"

namespace depth_polygon_nav {

struct MovingPoint {
  Point2 position;
  Point2 velocity;                                              ///< m/s
  double turn_after = std::numeric_limits<double>::infinity();  ///< m walked before turning back (turnDistance)
};
using MovingPoints = std::vector<MovingPoint, Eigen::aligned_allocator<MovingPoint>>;

/// Where `m` is predicted `t` seconds from now: on at its velocity, back the same way after turn_after metres.
Point2 predictedPosition(const MovingPoint& m, double t);

/// How far someone at `position` walking at `velocity` gets before turning back in front of the nearest of
/// `obstacles` in their way (within their shoulder width of their line); infinity with nothing in the way
/// within `reach` metres.
double turnDistance(const Point2& position, const Point2& velocity, const Points2& obstacles, double reach);

constexpr double kNoConflict = std::numeric_limits<double>::infinity();

/// The first time (s from now, up to `horizon`) at which the robot, at arc length `s0` of `track` with forward
/// speed `v0`, driving on (accelerating to limits.max_linear at limits.max_linear_accel) for `drive_time` s and
/// then braking at max_linear_accel to a standstill where it stays, comes within `clearance` (+ 0.1 m per second
/// ahead) of a moving point's predicted position; kNoConflict when it stays clear. The path's end stops it.
double firstConflict(const SampledPath& track, double s0, double v0, double drive_time, const FollowerParams& limits,
                     const MovingPoints& moving, double clearance, double horizon);

}  // namespace depth_polygon_nav
