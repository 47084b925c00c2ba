#include "depth_polygon_nav/avoidance/avoidance_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/polygon/polygon_ops.hpp"  // pointSegmentDistance

namespace depth_polygon_nav {

namespace {
// s: a control step shorter than this still counts as this long when checking one more step ahead.
constexpr double kMinStep = 0.1;
// m of slack by which driving on must beat standing before a standing robot starts out of someone's way (a
// near tie is not worth stepping into their lane for), and by which standing must beat driving on before a
// moving robot stops in someone's way (a near tie is not worth standing in it for).
constexpr double kEscapeGain = 0.05;
// s: from a standstill only someone about to walk into the robot this soon is escaped into their way; a
// conflict further ahead of a standing robot is waited out, its prediction is too uncertain to act on.
constexpr double kImminent = 1.5;
// Where someone crossing the path walked: remembered in cells of kWalkedCell m for kWalkedMemory s (about
// half the round trip of someone pacing a 4 m hall), at most kMaxWalkedCells of them. Walking within
// kAlongPath (cosine) of the path's direction is walking along it, not across.
constexpr double kWalkedCell = 0.1;
constexpr double kWalkedMemory = 6.0;
constexpr size_t kMaxWalkedCells = 4096;
constexpr double kAlongPath = 0.8;
constexpr double kFar = 1e6;  // m: a moving point this far out is a bad measurement, not someone to meet
// s of driving, then braking, that a robot stopped for someone walking must be able to make while it draws
// nearer to their way (it stops short of where it may no longer stand, with a second to spare).
constexpr double kApproach = 1.0;
// m: what the sensors' points of an obstacle scatter beyond the polygon the planner kept the clearance from
// (depth noise, the smoothing's tolerances): a path through a narrow gap is checked this much inside it.
constexpr double kPointScatter = 0.02;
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
  for (const auto& [value, name] : {std::pair{robot_radius, "robot_radius"},
                                    {margin, "margin"},
                                    {check_distance, "check_distance"},
                                    {clear_time, "clear_time"},
                                    {replan_timeout, "replan_timeout"},
                                    {stopped_speed, "stopped_speed"},
                                    {yaw_goal_tolerance, "yaw_goal_tolerance"},
                                    {wait_time, "wait_time"},
                                    {prediction_time, "prediction_time"}}) {
    if (!(value >= 0.0) || !std::isfinite(value))
      throw ParameterError(std::string("avoidance supervisor: ") + name + " must be >= 0, got " +
                           std::to_string(value));
  }
}

SupervisorParams SupervisorParams::from(const ParameterSource& src) {
  SupervisorParams p;
  p.follower = FollowerParams::from(src);
  for (auto [field, name] : {std::pair{&p.robot_radius, "robot_radius"},
                             {&p.margin, "margin"},
                             {&p.check_distance, "check_distance"},
                             {&p.clear_time, "clear_time"},
                             {&p.replan_timeout, "replan_timeout"},
                             {&p.stopped_speed, "stopped_speed"},
                             {&p.yaw_goal_tolerance, "yaw_goal_tolerance"},
                             {&p.wait_time, "wait_time"},
                             {&p.prediction_time, "prediction_time"}})
    *field = src.get(name, *field);
  p.validate();
  return p;
}

AvoidanceSupervisor::AvoidanceSupervisor(const SupervisorParams& params) : params_(params), follower_(params.follower) {
  params_.validate();
}

void AvoidanceSupervisor::setPath(const Path& path, double clearance) {
  if (path.empty()) return;  // no path found: keep the previous one (checked before it is driven)
  // The goal's position is reached: the planner's replans of it (from where the robot stands) would restart
  // following on every plan and keep interrupting the turn on the spot.
  if (state_ == AvoidanceState::kTurning) return;
  if (stoppedForBlocker() && last_time_ - state_since_ < params_.wait_time) {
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
  const double planned = path_clearance_ - kPointScatter;  // NaN (a bad message) compares false: the full radius
  return std::max(params_.robot_radius, std::min(params_.robot_radius + params_.margin, planned));
}

void AvoidanceSupervisor::setParams(const SupervisorParams& params) {
  params.validate();
  follower_.setParams(params.follower);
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
  for (MovingPoint& m : moving_)
    m.turn_after = turnDistance(m.position, m.velocity, obstacles_, m.velocity.norm() * params_.prediction_time);
}

PlanOutcome AvoidanceSupervisor::walkerOutcome(double drive_time) const {
  if ((moving_.empty() && walked_.empty()) || !follower_.hasPath()) return {};
  return predictPlan(follower_.track(), follower_.progress(), follower_.lastCommand().linear, drive_time,
                     params_.follower, moving_, params_.robot_radius + params_.margin, params_.prediction_time,
                     walked_);
}

void AvoidanceSupervisor::rememberWalked(double now) {
  // Someone crossing the path walks back the same way: where they walked stays out of bounds for standing a
  // while. Someone walking along the path (ahead of the robot, or towards it) is not remembered: the robot would
  // never find a place to stop behind them.
  if (follower_.hasPath()) {
    const double s0 = follower_.progress();
    const Point2 along = follower_.track().at(s0 + 0.1) - follower_.track().at(s0);
    for (const MovingPoint& m : moving_) {
      const double speed = m.velocity.norm();
      if (!(along.norm() > 0.0) || std::abs(m.velocity.dot(along)) > kAlongPath * speed * along.norm()) continue;
      const auto cell = cellKey(m.position, 1.0 / kWalkedCell);
      if (!cell) continue;
      const auto known = walked_cells_.find(*cell);
      if (known != walked_cells_.end())
        known->second = {m.position, now};  // refreshed also when the memory is full
      else if (walked_cells_.size() < kMaxWalkedCells)
        walked_cells_.emplace(*cell, std::make_pair(m.position, now));
    }
  }
  walked_.clear();
  for (auto it = walked_cells_.begin(); it != walked_cells_.end();) {
    if (now - it->second.second > kWalkedMemory || now < it->second.second) {
      it = walked_cells_.erase(it);
    } else {
      walked_.push_back(it->second.first);
      ++it;
    }
  }
}

bool AvoidanceSupervisor::walkerAllowsStep(double dt, const PlanOutcome& drive) const {
  return drive.clear() || walkerOutcome(std::max(dt, kMinStep)).clear();
}

bool AvoidanceSupervisor::escapes(const PlanOutcome& drive, double within, double gain) const {
  const PlanOutcome stay = walkerOutcome(0.0);
  return stay.conflict < within && drive.slack > stay.slack + gain;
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
  state_since_ = now;
}

SupervisorOutput AvoidanceSupervisor::update(const PlanarPose& pose, double now) {
  const double dt = last_time_ < 0.0 ? 0.0 : std::max(0.0, now - last_time_);
  last_time_ = now;
  rememberWalked(now);
  SupervisorOutput out;

  // After a stop every path, new or old, has to stay clear for clear_time before the robot drives it:
  // a person right in front of the sensor is not seen (the Kinect's minimum range), so a path that merely
  // looks clear at once is not trusted.
  if (new_path_) {
    new_path_ = false;
    if (!stoppedForBlocker()) enter(AvoidanceState::kFollowing, now);
  }

  switch (state_) {
    case AvoidanceState::kIdle:
    case AvoidanceState::kDone:
    case AvoidanceState::kFailed:
      out.command = follower_.brake(dt);  // the goal is reached moving slowly: stop within the limits
      break;

    case AvoidanceState::kFollowing: {
      // Locate the robot on the path first so the check starts where the robot is; command it only once the
      // way is known to be clear (a stop brakes from the speed it drives at, not from one raised this step).
      follower_.locate(pose);
      if (follower_.goalReached()) {
        enter(goal_yaw_ ? AvoidanceState::kTurning : AvoidanceState::kDone, now);
        out.command = follower_.brake(dt);
        break;
      }
      if (pathBlocked()) {
        enter(AvoidanceState::kBlocked, now);
        static_block_since_ = -1.0;
        detour_ = false;
        clear_since_ = -1.0;
        out.command = follower_.brake(dt);
        break;
      }
      // Someone walking: go on while a stop after the next step would still keep clear of them; else stop,
      // unless standing still is what meets them sooner (then drive on out of their way).
      const PlanOutcome drive = walkerOutcome(driveOnTime());
      if (!walkerAllowsStep(dt, drive) && !escapes(drive, kNoConflict, -kEscapeGain)) {
        enter(AvoidanceState::kBlocked, now);
        static_block_since_ = -1.0;
        detour_ = false;
        clear_since_ = now - params_.clear_time;  // the static points were clear: only the walker has to pass
        out.command = follower_.brake(dt);
        break;
      }
      out.command = follower_.update(pose, dt);
      break;
    }

    case AvoidanceState::kTurning: {
      // Arrived: brake the forward speed first, then turn on the spot to the goal's heading.
      const double error = goal_yaw_ ? std::remainder(*goal_yaw_ - pose.yaw, 2.0 * M_PI) : 0.0;
      if (std::abs(error) <= params_.yaw_goal_tolerance) {
        out.command = follower_.brake(dt);
        enter(AvoidanceState::kDone, now);
        break;
      }
      out.command = std::abs(follower_.lastCommand().linear) > params_.stopped_speed ? follower_.brake(dt)
                                                                                     : follower_.turnBy(error, dt);
      break;
    }

    case AvoidanceState::kBlocked:
    case AvoidanceState::kReplanning: {
      if (held_path_ && now - state_since_ >= params_.wait_time) {
        // The blocker stayed: drive the path around it (after clear_time, like every path after a stop).
        follower_.setPath(held_path_->path);
        path_clearance_ = held_path_->clearance;
        held_path_.reset();
        detour_ = true;
        clear_since_ = -1.0;
      }
      follower_.locate(pose);
      // A blockage that went away (a person walked past) or a new path around it: drive after clear_time.
      const bool blocked = pathBlocked();
      if (blocked) {
        clear_since_ = -1.0;
        if (static_block_since_ < 0.0) static_block_since_ = now;
      } else {
        static_block_since_ = -1.0;
        if (clear_since_ < 0.0) clear_since_ = now;
      }
      const bool clear_long_enough = !blocked && now - clear_since_ >= params_.clear_time;
      // Someone walking: drive on as soon as driving on keeps clear of them, or at once when they would walk
      // into the standing robot and driving on gets it out of their way. Only a way through counts for that:
      // edging forward while they pass closes in on their lane. Far from their way, though, driving on would
      // end standing in their lane and never be clear: meanwhile the robot draws nearer, while driving for
      // kApproach more and braking keeps clear of them and ends where it may stand (it stays stopped for them).
      const PlanOutcome drive = blocked ? PlanOutcome{} : walkerOutcome(driveOnTime());
      const bool approach = state_ == AvoidanceState::kReplanning && clear_long_enough && !drive.clear() &&
                            walkerOutcome(kApproach).clear();
      out.command = approach ? follower_.update(pose, dt) : follower_.brake(dt);
      const bool stopped = std::abs(out.command.linear) <= params_.stopped_speed &&
                           std::abs(out.command.angular) <= params_.stopped_speed;
      if (state_ == AvoidanceState::kBlocked && stopped) {
        out.command = VelocityCommand{};
        follower_.resetCommand();
        enter(AvoidanceState::kReplanning, now);
        out.request_replan = true;
      }
      if (!blocked && ((clear_long_enough && drive.clear()) || escapes(drive, kImminent, kEscapeGain))) {
        held_path_.reset();  // the old path cleared first: resume it
        out.blocker_gone = !detour_;
        enter(AvoidanceState::kFollowing, now);
        break;
      }
      // Giving up is for what stands in the way; waiting for people to walk past is not timed out.
      if (state_ == AvoidanceState::kReplanning && static_block_since_ >= 0.0 &&
          now - std::max(state_since_, static_block_since_) > params_.replan_timeout)
        enter(AvoidanceState::kFailed, now);
      break;
    }
  }
  out.state = state_;
  return out;
}

}  // namespace depth_polygon_nav
