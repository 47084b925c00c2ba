// Will the robot meet someone who walks? Each moving obstacle point is carried on at its velocity, the robot
// along its path under a speed plan (drive on for a while, then brake to a standstill within the limits), and
// the first time the two come closer than a clearance (growing with the time ahead, as the prediction gets
// worse) is the conflict; how close they come at worst is the plan's slack. The supervisor weighs three plans
// with it: brake now, drive one more control step and then brake (the robot can still stop clear: go on), and
// drive on through someone's way (it must be out of it before they come back).
// Nobody walks through a wall: someone heading for a static obstacle is predicted to turn around in front of it
// and come back, so the robot does not step into a corridor that its walker is about to walk back along.
#pragma once

#include <limits>
#include <vector>

#include "depth_polygon_nav/avoidance/path_follower.hpp"
#include "depth_polygon_nav/tracking/moving_point.hpp"

namespace depth_polygon_nav {

/// Where `m` is predicted `t` seconds from now: on at its velocity, back the same way after turn_after metres.
Point2 predictedPosition(const MovingPoint& m, double t);

/// How far someone at `position` walking at `velocity` gets before turning back in front of the nearest of
/// `obstacles` in their way (within their shoulder width of their line); infinity with nothing in the way
/// within `reach` metres.
double turnDistance(const Point2& position, const Point2& velocity, const Points2& obstacles, double reach);

constexpr double kNoConflict = std::numeric_limits<double>::infinity();

/// What one speed plan of the robot meets among the people who walk.
struct PlanOutcome {
  double conflict = kNoConflict;  ///< s from now of the first conflict; kNoConflict: none
  /// m: the least, over the plan, of the robot's distance to a predicted moving point minus the clearance
  /// needed then; negative in a conflict, by how deep its worst moment goes (standing in someone's way is
  /// deeper than grazing them while driving out of it). Infinity without moving points.
  double slack = std::numeric_limits<double>::infinity();
  bool clear() const { return conflict == kNoConflict; }
};

/// The robot at arc length `s0` of `track` with forward speed `v0` drives on (accelerating to
/// limits.max_linear at limits.max_linear_accel) for `drive_time` s, brakes at max_linear_accel to a
/// standstill and stands there for `stand_time` s (a plan is only safe if it ends somewhere the robot may
/// stay: stopping in the middle of someone's way is not). The clearance to every moving point's predicted
/// position is `clearance` + 0.1 m per second ahead, growing for at most `stand_time` s. The path's end stops
/// the robot. Where it comes to stand must also be out of everyone's way: their line of walking (on or back,
/// at walking speed for stand_time) and the places someone crossing the path walked lately (`walked`).
PlanOutcome predictPlan(const SampledPath& track, double s0, double v0, double drive_time, const FollowerParams& limits,
                        const MovingPoints& moving, double clearance, double stand_time, const Points2& walked = {});

}  // namespace depth_polygon_nav
