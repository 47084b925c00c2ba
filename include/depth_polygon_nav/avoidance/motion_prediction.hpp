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
#include "depth_polygon_nav/common/parameters.hpp"
#include "depth_polygon_nav/tracking/moving_point.hpp"

namespace depth_polygon_nav {

/// How people who walk are predicted (the names are the parameters').
struct PredictionParams {
  /// m of clearance added per second ahead: someone walking changes speed and heading, so the predicted position
  /// is trusted less the further ahead it lies.
  double clearance_growth = 0.1;
  /// m between the point seen of someone and the obstacle they turn around at. People turn at about arm's length
  /// from a wall (their centre ~0.5 m from it, the side seen ~0.2 m nearer); turning early is the cautious guess.
  double wall_turn_distance = 0.75;
  /// m either side of someone's line within which an obstacle is in their way (their shoulders).
  double walker_half_width = 0.3;
  /// m ahead of the point seen of someone within which static points are their own outline (parts the tracker has
  /// not joined to them yet) as often as a wall they are about to turn at: not taken for a wall.
  double walker_outline = 0.3;
  /// m/s someone's line of walking is taken at, at least (a velocity measured while they turn is slow).
  double walking_speed = 1.0;
  /// Throws ParameterError naming the parameter for a negative or non-finite value.
  void validate() const;
  /// Settings by the fields' names, defaults for missing ones; validated.
  static PredictionParams from(const ParameterSource& source);
};

/// Where `m` is predicted `t` seconds from now: on at its velocity, back the same way after turn_after metres.
Point2 predictedPosition(const MovingPoint& m, double t);

/// How far someone at `position` walking at `velocity` gets before turning back in front of the nearest of
/// `obstacles` in their way (within walker_half_width of their line, beyond walker_outline, turning
/// wall_turn_distance before it); infinity with nothing in the way within `reach` metres.
double turnDistance(const Point2& position, const Point2& velocity, const Points2& obstacles, double reach,
                    const PredictionParams& prediction = {});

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
/// position is `clearance` + clearance_growth per second ahead, growing for at most `stand_time` s. The path's end
/// stops the robot. Where it comes to stand must also be out of everyone's way: their line of walking (on or back,
/// at walking_speed for stand_time) and the places someone crossing the path walked lately (`walked`).
PlanOutcome predictPlan(const SampledPath& track, double s0, double v0, double drive_time, const FollowerParams& limits,
                        const MovingPoints& moving, double clearance, double stand_time, const Points2& walked = {},
                        const PredictionParams& prediction = {});

}  // namespace depth_polygon_nav
