#include "depth_polygon_nav/avoidance/avoidance_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"  // pointSegmentDistance

namespace depth_polygon_nav {

namespace {
// Bounds, not settings (the tuned values are SupervisorParams'): a moving point this far out (m) is a bad
// measurement, not someone to meet; moving points are thinned to one per cell of kWalkerCell m (a walking person
// gives thousands of depth points, one per 5 cm is enough to predict where they go); the path's direction at the
// robot is taken over kDirectionSpan m of it.
constexpr double kFar = 1e6;
constexpr double kWalkerCell = 0.05;
constexpr double kDirectionSpan = 0.1;
}  // namespace

std::string toString(AvoidanceState s) {
  switch (s) {
    case AvoidanceState::kIdle:
      return "idle";
    case AvoidanceState::kFollowing:
      return "following";
    case AvoidanceState::kTurning:
      return "turning";
    case AvoidanceState::kBlocked:
      return "blocked";
    case AvoidanceState::kReplanning:
      return "replanning";
    case AvoidanceState::kDone:
      return "done";
    case AvoidanceState::kFailed:
      return "failed";
  }
  return "unknown";
}

void SupervisorParams::validate() const {
  follower.validate();
  prediction.validate();
  crossing.validate();
  for (const auto& [value, name] : {std::pair{robot_radius, "robot_radius"},
                                    {margin, "margin"},
                                    {check_distance, "check_distance"},
                                    {clear_time, "clear_time"},
                                    {replan_timeout, "replan_timeout"},
                                    {stopped_speed, "stopped_speed"},
                                    {yaw_goal_tolerance, "yaw_goal_tolerance"},
                                    {wait_time, "wait_time"},
                                    {prediction_time, "prediction_time"},
                                    {drive_on_factor, "drive_on_factor"},
                                    {min_step_time, "min_step_time"},
                                    {escape_gain, "escape_gain"},
                                    {imminent_time, "imminent_time"},
                                    {approach_time, "approach_time"},
                                    {point_scatter, "point_scatter"}}) {
    if (!(value >= 0.0) || !std::isfinite(value))
      throw ParameterError(std::string("avoidance supervisor: ") + name + " must be >= 0, got " +
                           std::to_string(value));
  }
}

SupervisorParams SupervisorParams::from(const ParameterSource& src) {
  SupervisorParams p;
  p.follower = FollowerParams::from(src);
  p.prediction = PredictionParams::from(src);
  p.crossing = CrossingMemoryParams::from(src);
  for (auto [field, name] : {std::pair{&p.robot_radius, "robot_radius"},
                             {&p.margin, "margin"},
                             {&p.check_distance, "check_distance"},
                             {&p.clear_time, "clear_time"},
                             {&p.replan_timeout, "replan_timeout"},
                             {&p.stopped_speed, "stopped_speed"},
                             {&p.yaw_goal_tolerance, "yaw_goal_tolerance"},
                             {&p.wait_time, "wait_time"},
                             {&p.prediction_time, "prediction_time"},
                             {&p.drive_on_factor, "drive_on_factor"},
                             {&p.min_step_time, "min_step_time"},
                             {&p.escape_gain, "escape_gain"},
                             {&p.imminent_time, "imminent_time"},
                             {&p.approach_time, "approach_time"},
                             {&p.point_scatter, "point_scatter"}})
    *field = src.get(name, *field);
  p.validate();
  return p;
}

AvoidanceSupervisor::AvoidanceSupervisor(const SupervisorParams& params)
    : params_(params), follower_(params.follower), moving_thinning_(kWalkerCell), crossings_(params.crossing) {
  params_.validate();
}

void AvoidanceSupervisor::setPath(const Path& path, double clearance) {
  if (path.empty()) return;  // no path found: keep the previous one (checked before it is driven)
  // The goal's position is reached: the planner's replans of it (from where the robot stands) would restart
  // following on every plan and keep interrupting the turn on the spot.
  if (state_ == AvoidanceState::kTurning) return;
  // Within wait_time of the stop, as of the last update.
  if (stoppedForBlocker() && !in_state_.ranFor(params_.wait_time, last_step_.since().value_or(0.0))) {
    held_path_ = PlannedPath{path, clearance};  // the blocker may walk on: the old path gets wait_time to clear
    return;
  }
  held_path_.reset();
  if (stoppedForBlocker()) detour_ = true;
  follower_.setPath(path);
  path_clearance_ = clearance;
  new_path_ = true;
}

double AvoidanceSupervisor::checkRadius() const {
  // NaN (a bad message) compares false: the full radius.
  const double planned = path_clearance_ - params_.point_scatter;
  return std::max(params_.robot_radius, std::min(params_.robot_radius + params_.margin, planned));
}

void AvoidanceSupervisor::setParams(const SupervisorParams& params) {
  params.validate();
  follower_.setParams(params.follower);
  crossings_.setParams(params.crossing);
  params_ = params;
}

void AvoidanceSupervisor::cancel() {
  follower_.clearPath();  // the last command is kept: idle brakes from it within the limits
  new_path_ = false;
  held_path_.reset();
  goal_yaw_.reset();
  state_ = AvoidanceState::kIdle;
}

void AvoidanceSupervisor::setObstacles(const Points2& points, const Points2& velocities) {
  obstacles_.clear();
  moving_.clear();
  const bool predict = params_.prediction_time > 0.0 && velocities.size() == points.size();
  Points2 walking, walking_velocity;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!predict || velocities[i].isZero() || !isFinite(velocities[i])) {
      obstacles_.push_back(points[i]);
      continue;
    }
    if (!(points[i].cwiseAbs().maxCoeff() < kFar)) continue;  // not finite or absurdly far: cannot reach us
    walking.push_back(points[i]);
    walking_velocity.push_back(velocities[i]);
  }
  // A walking person gives thousands of depth points: one per 5 cm cell is enough to predict where they go.
  for (const size_t i : moving_thinning_.keep(walking)) moving_.push_back({walking[i], walking_velocity[i]});
  // Static points within walker_outline of someone walking are of them (another sensor, or a moment before
  // their speed was known), not a wall they turn at.
  const double outline = params_.prediction.walker_outline;
  Points2 walls;
  for (const Point2& q : obstacles_)
    if (std::none_of(moving_.begin(), moving_.end(),
                     [&](const MovingPoint& m) { return (m.position - q).squaredNorm() <= outline * outline; }))
      walls.push_back(q);
  for (MovingPoint& m : moving_)
    m.turn_after =
        turnDistance(m.position, m.velocity, walls, m.velocity.norm() * params_.prediction_time, params_.prediction);
}

PlanOutcome AvoidanceSupervisor::walkerOutcome(double drive_time) const {
  if ((moving_.empty() && crossings_.empty()) || !follower_.hasPath()) return {};
  return predictPlan(follower_.track(), follower_.progress(), follower_.lastCommand().linear, drive_time,
                     params_.follower, moving_, params_.robot_radius + params_.margin, params_.prediction_time,
                     crossings_.points(), params_.prediction);
}

void AvoidanceSupervisor::rememberCrossings(double now) {
  Point2 along = Point2::Zero();  // without a path nobody crosses it: the memory only ages
  if (follower_.hasPath()) {
    const double s0 = follower_.progress();
    along = follower_.track().at(s0 + kDirectionSpan) - follower_.track().at(s0);
  }
  crossings_.update(moving_, along, now);
}

bool AvoidanceSupervisor::walkerAllowsStep(double dt, const PlanOutcome& drive) const {
  return drive.clear() || walkerOutcome(std::max(dt, params_.min_step_time)).clear();
}

bool AvoidanceSupervisor::escapes(const PlanOutcome& drive, double within, double gain) const {
  const PlanOutcome stay = walkerOutcome(0.0);
  if (!(stay.conflict < within)) return false;
  // Driving on that meets nobody within prediction_time while standing does is the way out, however close a
  // walker is predicted beyond it: there clearance_growth, not what is seen, makes the slack.
  return drive.slack > stay.slack + gain ||
         (params_.prediction_time > 0.0 && drive.conflict >= params_.prediction_time);
}

bool AvoidanceSupervisor::pathBlocked() const { return pathBlockedBy(obstacles_); }

std::optional<Point2> AvoidanceSupervisor::blockerOnPath(const Points2& obstacles) const {
  if (!follower_.hasPath() || obstacles.empty()) return std::nullopt;
  const double s0 = follower_.progress();
  const Points2 ahead = follower_.track().slice(s0, s0 + params_.check_distance);
  const double r = checkRadius();
  // Bounding box of the checked stretch grown by r: most points fail this cheap test.
  Point2 lo = ahead.front(), hi = ahead.front();
  for (const auto& p : ahead) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= r;
  hi.array() += r;
  for (const auto& q : obstacles) {
    if (!isFinite(q) || (q.array() < lo.array()).any() || (q.array() > hi.array()).any()) continue;
    for (size_t i = 0; i + 1 < ahead.size(); ++i)  // slice() gives at least two points
      if (pointSegmentDistance(q, ahead[i], ahead[i + 1]) < r) return q;
  }
  return std::nullopt;
}

bool AvoidanceSupervisor::stoppedForBlocker() const {
  return state_ == AvoidanceState::kBlocked || state_ == AvoidanceState::kReplanning;
}

void AvoidanceSupervisor::enter(AvoidanceState s, double now) {
  state_ = s;
  in_state_.start(now);
}

SupervisorOutput AvoidanceSupervisor::update(const PlanarPose& pose, double now) {
  const double dt = std::max(0.0, last_step_.elapsed(now).value_or(0.0));
  last_step_.start(now);
  rememberCrossings(now);

  // After a stop every path, new or old, has to stay clear for clear_time before the robot drives it:
  // a person right in front of the sensor is not seen (the Kinect's minimum range), so a path that merely
  // looks clear at once is not trusted.
  if (new_path_) {
    new_path_ = false;
    if (!stoppedForBlocker()) enter(AvoidanceState::kFollowing, now);
  }

  SupervisorOutput out;
  switch (state_) {
    case AvoidanceState::kIdle:
    case AvoidanceState::kDone:
    case AvoidanceState::kFailed:
      out.command = follower_.brake(dt);  // the goal is reached moving slowly: stop within the limits
      break;
    case AvoidanceState::kFollowing:
      out.command = follow(pose, now, dt);
      break;
    case AvoidanceState::kTurning:
      out.command = turn(pose, now, dt);
      break;
    case AvoidanceState::kBlocked:
    case AvoidanceState::kReplanning:
      waitForClearWay(pose, now, dt, out);
      break;
  }
  out.state = state_;
  return out;
}

VelocityCommand AvoidanceSupervisor::follow(const PlanarPose& pose, double now, double dt) {
  // Locate the robot on the path first so the check starts where the robot is; command it only once the
  // way is known to be clear (a stop brakes from the speed it drives at, not from one raised this step).
  follower_.locate(pose);
  if (follower_.goalReached()) {
    enter(AvoidanceState::kTurning, now);  // to the goal's heading, if it has one, and to rest
    return follower_.brake(dt);
  }
  if (pathBlocked()) return stop(now, dt, false);
  // Someone walking: go on while a stop after the next step would still keep clear of them; else stop,
  // unless standing still is what meets them sooner (then drive on out of their way).
  const PlanOutcome drive = walkerOutcome(driveOnTime());
  if (!walkerAllowsStep(dt, drive) && !escapes(drive, kNoConflict, -params_.escape_gain)) return stop(now, dt, true);
  return follower_.update(pose, dt);
}

VelocityCommand AvoidanceSupervisor::stop(double now, double dt, bool for_walker) {
  enter(AvoidanceState::kBlocked, now);
  static_block_.reset();
  detour_ = false;
  if (for_walker)
    clear_.start(now - params_.clear_time);  // the static points were clear: only the walker has to pass
  else
    clear_.reset();
  return follower_.brake(dt);
}

VelocityCommand AvoidanceSupervisor::turn(const PlanarPose& pose, double now, double dt) {
  // Arrived: brake the forward speed first, then turn on the spot to the goal's heading. Done only at rest
  // on it: a turn braked on entering the tolerance carries on past it, so the heading is judged once stopped.
  const double error = goal_yaw_ ? std::remainder(*goal_yaw_ - pose.yaw, 2.0 * M_PI) : 0.0;
  if (std::abs(error) <= params_.yaw_goal_tolerance) {
    const VelocityCommand command = follower_.brake(dt);
    if (std::abs(command.linear) <= params_.stopped_speed && std::abs(command.angular) <= params_.stopped_speed)
      enter(AvoidanceState::kDone, now);
    return command;
  }
  return std::abs(follower_.lastCommand().linear) > params_.stopped_speed ? follower_.brake(dt)
                                                                          : follower_.turnBy(error, dt);
}

void AvoidanceSupervisor::takeHeldPath(double now) {
  if (!held_path_ || !in_state_.ranFor(params_.wait_time, now)) return;
  // The blocker stayed: drive the path around it (after clear_time, like every path after a stop).
  follower_.setPath(held_path_->path);
  path_clearance_ = held_path_->clearance;
  held_path_.reset();
  detour_ = true;
  clear_.reset();
}

void AvoidanceSupervisor::timeBlockage(bool blocked, double now) {
  if (blocked) {
    clear_.reset();
    static_block_.keepOrStart(now);
  } else {
    static_block_.reset();
    clear_.keepOrStart(now);
  }
}

bool AvoidanceSupervisor::replanTimedOut(double now) const {
  // Giving up is for what stands in the way; waiting for people to walk past is not timed out.
  if (state_ != AvoidanceState::kReplanning || !static_block_.running()) return false;
  return std::min(*in_state_.elapsed(now), *static_block_.elapsed(now)) > params_.replan_timeout;
}

void AvoidanceSupervisor::waitForClearWay(const PlanarPose& pose, double now, double dt, SupervisorOutput& out) {
  takeHeldPath(now);
  follower_.locate(pose);
  // A blockage that went away (a person walked past) or a new path around it: drive after clear_time.
  const bool blocked = pathBlocked();
  timeBlockage(blocked, now);
  const bool clear_long_enough = !blocked && clear_.ranFor(params_.clear_time, now);
  // Someone walking: drive on as soon as driving on keeps clear of them, or at once when they would walk
  // into the standing robot and driving on gets it out of their way. Only a way through counts for that:
  // edging forward while they pass closes in on their lane. Far from their way, though, driving on would
  // end standing in their lane and never be clear: meanwhile the robot draws nearer, while driving for
  // approach_time more and braking keeps clear of them and ends where it may stand (it stays stopped for them).
  const PlanOutcome drive = blocked ? PlanOutcome{} : walkerOutcome(driveOnTime());
  const bool approach = state_ == AvoidanceState::kReplanning && clear_long_enough && !drive.clear() &&
                        walkerOutcome(params_.approach_time).clear();
  out.command = approach ? follower_.update(pose, dt) : follower_.brake(dt);
  const bool stopped =
      std::abs(out.command.linear) <= params_.stopped_speed && std::abs(out.command.angular) <= params_.stopped_speed;
  if (state_ == AvoidanceState::kBlocked && stopped) {
    out.command = VelocityCommand{};
    follower_.resetCommand();
    enter(AvoidanceState::kReplanning, now);
    out.request_replan = true;
  }
  if (!blocked &&
      ((clear_long_enough && drive.clear()) || escapes(drive, params_.imminent_time, params_.escape_gain))) {
    held_path_.reset();  // the old path cleared first: resume it
    out.blocker_gone = !detour_;
    enter(AvoidanceState::kFollowing, now);
    return;
  }
  if (replanTimedOut(now)) enter(AvoidanceState::kFailed, now);
}

}  // namespace depth_polygon_nav
