// The obstacle avoidance loop of thesis 4.4.5 (table 4.2) as a ROS-free state machine: follow the planned
// path while the Kinect keeps looking; when an obstacle point comes within the robot's radius (+ margin) of
// the path ahead, stop and wait for a plan on the rebuilt model; keep the previous path and drive it on when
// the blocking points are gone long enough (a person who walked past) and no new path came.
//
//   idle ──path──> following ──goal reached──> [turning to the goal's yaw, when one is set] ──> done
//                   │    ^
//        blocked ahead   │ the path (a new one, or else the old one) clear for clear_time
//                   v    │
//                blocked ──stopped──> replanning ──replan_timeout──> failed
//                                  (static points block it that long; waiting for people to pass does not fail)
//
// A new non-empty path replaces the old one in every state but turning (the goal's position is reached then,
// and the planner's replans of the same goal would interrupt the turn); while blocked or replanning it, like the old
// one, must stay clear for clear_time before the robot drives it (what stands right in front of the sensor
// is not seen, so a path that only looks clear is not trusted at once). An empty path (the planner found
// none) is not a new path: the supervisor keeps the one it has. A path around the blocker that comes within
// wait_time of the stop is held back: a person who walks on clears the old path first and the robot resumes it
// (table 4.2); only a blocker still there after wait_time is driven around.
//
// People who walk: obstacle points that come with a velocity (ObstacleTracker) are not checked where they are
// but where they will be (motion_prediction.hpp), for prediction_time seconds. The robot drives on while, after
// one more step, braking or driving on would still keep clear of them; otherwise it stops (blocked, as above)
// unless they would
// soon walk into the standing robot and driving on meets them later: then it drives on out of their way, also
// from a standstill. A stop for someone
// walking ends as soon as driving on keeps clear of them (not merely one more step: edging forward while they
// pass would close in on their way). Stopped far from their way, where driving on would end standing in their
// lane, the robot draws nearer while it waits (replanning), as long as driving approach_time more and braking
// keeps clear of them and ends where it may stand. The tuned figures of all this are SupervisorParams'.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "depth_polygon_nav/common/parameters.hpp"
#include "depth_polygon_nav/avoidance/crossing_memory.hpp"
#include "depth_polygon_nav/avoidance/motion_prediction.hpp"
#include "depth_polygon_nav/avoidance/path_follower.hpp"
#include "depth_polygon_nav/avoidance/point_thinning.hpp"
#include "depth_polygon_nav/avoidance/stopwatch.hpp"

namespace depth_polygon_nav {

enum class AvoidanceState { kIdle, kFollowing, kTurning, kBlocked, kReplanning, kDone, kFailed };
std::string toString(AvoidanceState s);

struct SupervisorParams {
  FollowerParams follower;
  double robot_radius = 0.25;       ///< m, the robot as a disc
  double margin = 0.05;             ///< m added to robot_radius for the blocking test (thesis: none)
  double check_distance = 1.2;      ///< m of path ahead of the robot that is checked
  double clear_time = 1.0;          ///< s the old path must stay clear before it is resumed
  double replan_timeout = 15.0;     ///< s blocked by static points without a plan before giving up (failed)
  double stopped_speed = 0.02;      ///< m/s (and rad/s) below which the robot counts as stopped
  double yaw_goal_tolerance = 0.1;  ///< rad off the goal's yaw that counts as turned (with a goal yaw)
  double wait_time = 2.0;           ///< s after a stop during which a path around the blocker is held back
  double prediction_time = 3.0;     ///< s moving obstacles are predicted ahead; 0: they block where they are
  /// The plan of driving on drives drive_on_factor x prediction_time s before it brakes: long enough to cross
  /// someone's way and stand beyond it.
  double drive_on_factor = 2.0;
  /// s: a control step shorter than this still counts as this long when checking one more step ahead.
  double min_step_time = 0.1;
  /// m of slack by which driving on must beat standing before a standing robot starts out of someone's way (a
  /// near tie is not worth stepping into their lane for), and by which standing must beat driving on before a
  /// moving robot stops in someone's way (a near tie is not worth standing in it for).
  double escape_gain = 0.05;
  /// s: from a standstill only someone about to walk into the robot this soon is escaped into their way; a
  /// conflict further ahead of a standing robot is waited out, its prediction is too uncertain to act on.
  double imminent_time = 1.5;
  /// s of driving, then braking, that a robot stopped for someone walking must be able to make while it draws
  /// nearer to their way (it stops short of where it may no longer stand, with time to spare).
  double approach_time = 1.0;
  /// m: what the sensors' points of an obstacle scatter beyond the polygon the planner kept the clearance from
  /// (depth noise, the smoothing's tolerances): a path through a narrow gap is checked this much inside it.
  double point_scatter = 0.02;
  PredictionParams prediction;    ///< how people who walk are predicted
  CrossingMemoryParams crossing;  ///< where people crossing the path walked lately
  /// Throws ParameterError naming the parameter for negative or non-finite values (the follower's, the
  /// prediction's and the crossing memory's too).
  void validate() const;
  /// Settings by name (the fields' names; the follower's, the prediction's and the crossing memory's too, e.g.
  /// "lookahead", "walking_speed", "crossing_memory"), defaults for missing ones; validated (throws ParameterError).
  static SupervisorParams from(const ParameterSource& source);
};

struct SupervisorOutput {
  VelocityCommand command;
  AvoidanceState state = AvoidanceState::kIdle;
  bool request_replan = false;  ///< true once, when the robot has stopped in front of a blockage
  /// True once, when the robot drives on along the path it stopped on because the blockage went (no path
  /// around it was taken meanwhile): what was sent to the planner about it no longer holds.
  bool blocker_gone = false;
};

class AvoidanceSupervisor {
 public:
  explicit AvoidanceSupervisor(const SupervisorParams& params = {});

  /// A path from the planner (in the pose's frame). Empty: the planner found none (see the header comment).
  /// `clearance`: the path's least distance to what the planner planned around (m; LineArcPath's clearance).
  /// The blocking check keeps robot_radius + margin from the path, or, where the planner could leave less (a
  /// narrow door), that clearance less the points' noise, never less than robot_radius: otherwise the walls
  /// of the door would block the very path planned through it, and every replan would give it again.
  void setPath(const Path& path, double clearance = std::numeric_limits<double>::infinity());
  /// The latest obstacle points the sensors see (world frame) and the velocity of each (m/s; empty: all static);
  /// replaces the previous set.
  void setObstacles(const Points2& points, const Points2& velocities = {});
  /// New settings from the next update on; the path, the state and its timers are kept (live tuning).
  /// Throws ParameterError and keeps the old ones when `params` is invalid.
  void setParams(const SupervisorParams& params);
  const SupervisorParams& params() const { return params_; }
  /// The heading to turn to on the spot once the path's end is reached; nullopt: none (done on arrival).
  void setGoalYaw(std::optional<double> yaw) { goal_yaw_ = yaw; }
  /// Forgets the path and the goal yaw: idle, braking from the last command within the deceleration limits.
  void cancel();

  /// One control step at time `now` (s, monotonic) with the robot at `pose`.
  SupervisorOutput update(const PlanarPose& pose, double now);

  AvoidanceState state() const { return state_; }
  const PathFollower& follower() const { return follower_; }
  /// Distance from the path within which an obstacle point blocks it (see setPath).
  double checkRadius() const;
  /// True when a static obstacle point lies within checkRadius() of the path between the robot's
  /// progress and check_distance further on.
  bool pathBlocked() const;
  /// The same test for other points (e.g. a new frame's, before the next update decides on them).
  bool pathBlockedBy(const Points2& points) const { return blockerOnPath(points).has_value(); }
  /// The obstacle points the last setObstacles() judged static (walkers' points left out).
  const Points2& staticObstacles() const { return obstacles_; }
  /// The points of people walking, one per cell, with their velocity and where they turn (setObstacles).
  const MovingPoints& walkers() const { return moving_; }
  /// The first of `points` within checkRadius() of the next check_distance of path, if any.
  std::optional<Point2> blockerOnPath(const Points2& points) const;
  /// What the robot meets among the moving obstacles if it drives on for `drive_time` s, brakes and stands for
  /// prediction_time s (predictPlan); clear without moving obstacles or with prediction_time 0.
  PlanOutcome walkerOutcome(double drive_time) const;
  /// s the plan of driving on drives before it brakes: long enough to cross someone's way and stand beyond it.
  double driveOnTime() const { return params_.drive_on_factor * params_.prediction_time; }
  /// The places someone crossing the path walked lately (no plan may end standing there).
  const CrossingMemory& crossings() const { return crossings_; }

 private:
  bool stoppedForBlocker() const;  ///< blocked or replanning
  /// After one more step of `dt` the robot can still keep clear of everyone walking: by braking or by driving on
  /// (`drive`: walkerOutcome(driveOnTime()), computed once a step).
  bool walkerAllowsStep(double dt, const PlanOutcome& drive) const;
  /// Standing, the robot would be walked into within `within` s, and driving on (`drive`) comes less close
  /// (by `gain` m).
  bool escapes(const PlanOutcome& drive, double within, double gain) const;
  void enter(AvoidanceState s, double now);
  /// Notes where the moving points that cross the path are now, forgets what is older than the memory.
  void rememberCrossings(double now);

  // The steps of update(), one per state.
  /// Following: on along the path, or a stop (blocked) for what is on it or someone walking into it, or arrival.
  VelocityCommand follow(const PlanarPose& pose, double now, double dt);
  /// Enters blocked and brakes; `for_walker`: only someone walking stopped the robot (the static points are clear).
  VelocityCommand stop(double now, double dt, bool for_walker);
  /// Arrived: brakes the forward speed, then turns on the spot to the goal's yaw; done once there.
  VelocityCommand turn(const PlanarPose& pose, double now, double dt);
  /// Blocked or replanning: waits for the way to clear (or the held path's turn), draws nearer to someone's way,
  /// asks for a plan once stopped, resumes following or gives up.
  void waitForClearWay(const PlanarPose& pose, double now, double dt, SupervisorOutput& out);
  /// After wait_time the path held back is driven: the blocker stayed.
  void takeHeldPath(double now);
  /// The clear and static-blockage timers after this step's check (`blocked`).
  void timeBlockage(bool blocked, double now);
  /// Replanning, static points have blocked the path for replan_timeout (since the stop, at the earliest).
  bool replanTimedOut(double now) const;

  SupervisorParams params_;
  PathFollower follower_;
  Points2 obstacles_;    ///< static points
  MovingPoints moving_;  ///< one per walker cell
  PointThinning moving_thinning_;
  CrossingMemory crossings_;
  AvoidanceState state_ = AvoidanceState::kIdle;
  bool new_path_ = false;
  bool detour_ = false;  ///< a path planned since the last stop was taken
  struct PlannedPath {
    Path path;
    double clearance;  ///< as setPath() was given it
  };
  std::optional<PlannedPath> held_path_;  ///< a path that came within wait_time of the stop

  double path_clearance_ = std::numeric_limits<double>::infinity();  ///< the driven path's
  std::optional<double> goal_yaw_;
  Stopwatch in_state_;      ///< since the state was entered
  Stopwatch clear_;         ///< since the path was seen clear again after a stop; stopped while blocked
  Stopwatch static_block_;  ///< since static points block the path while stopped; stopped while they do not
  Stopwatch last_step_;     ///< since the last update (its time)
};

}  // namespace depth_polygon_nav
