#include "depth_polygon_nav/ros/avoidance_ros.hpp"

#include <geometry_msgs/Twist.h>
#include <std_msgs/String.h>
#include <tf2/utils.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "depth_polygon_nav/planning/blocker_polygons.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/planner_conversions.hpp"

namespace depth_polygon_nav {

namespace {
// A path counts as one to the active goal when it ends this close to it (the Planner places the goal with the
// transform it had; odometry drift between map and odom moves it a little in between).
constexpr double kGoalMatch = 0.25;     // m
constexpr double kScanTfTimeout = 0.5;  // s a scan may wait for its transform
constexpr size_t kScanQueue = 3;

/// The scan's returns within its valid range, in the frame `t` maps the scan's frame into.
Points2 scanPoints(const sensor_msgs::LaserScan& scan, const geometry_msgs::TransformStamped& t) {
  const Eigen::Isometry3d to_fixed = tf2::transformToEigen(t);
  Points2 out;
  out.reserve(scan.ranges.size());
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min || r > scan.range_max) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const Eigen::Vector3d p = to_fixed * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.0);
    out.emplace_back(p.x(), p.y());
  }
  return out;
}

bool isZero(const geometry_msgs::Twist& t) { return t.linear.x == 0.0 && t.angular.z == 0.0; }
}  // namespace

AvoidanceRos::AvoidanceRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), diagnostics_(nh, pnh, name, pnh.param("expected_rate", 0.0)) {
  time_jumps_.onJump([this] {
    tf_buffer_.clear();
    const ros::Time now = ros::Time::now();
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& q : scan_queues_)
      if (q) q->clear();
    // The points are still where they were in the fixed frame: they count from the new time, not from the old.
    for (Obstacles& o : obstacles_)
      if (!o.stamp.isZero()) o.stamp = now;
    for (ObstacleTracker& t : trackers_) t.reset();
    newest_.fill(ros::Time());
  });
  pnh_.param<std::string>("fixed_frame", fixed_frame_, "odom");
  pnh_.param<std::string>("robot_frame", robot_frame_, "base_footprint");

  // The cfg's names start from what the parameter server says, then every change goes through from().
  const SupervisorParams defaults;
  using Live = LiveParameters<AvoidanceConfig>;
  Live::seed(pnh_, "max_linear", defaults.follower.max_linear);
  Live::seed(pnh_, "max_angular", defaults.follower.max_angular);
  Live::seed(pnh_, "max_linear_accel", defaults.follower.max_linear_accel);
  Live::seed(pnh_, "max_angular_accel", defaults.follower.max_angular_accel);
  Live::seed(pnh_, "lookahead", defaults.follower.lookahead);
  Live::seed(pnh_, "check_distance", defaults.check_distance);
  Live::seed(pnh_, "margin", defaults.margin);
  Live::seed(pnh_, "clear_time", defaults.clear_time);
  Live::seed(pnh_, "replan_timeout", defaults.replan_timeout);
  Live::seed(pnh_, "wait_time", defaults.wait_time);
  Live::seed(pnh_, "prediction_time", defaults.prediction_time);
  Live::seed(pnh_, "drive_on_factor", defaults.drive_on_factor);
  Live::seed(pnh_, "clearance_growth", defaults.prediction.clearance_growth);
  Live::seed(pnh_, "crossing_memory", defaults.crossing.memory);
  Live::seed(pnh_, "point_scatter", defaults.point_scatter);
  Live::seed(pnh_, "xy_goal_tolerance", pnh_.param("goal_tolerance", defaults.follower.goal_tolerance));
  Live::seed(pnh_, "yaw_goal_tolerance", defaults.yaw_goal_tolerance);
  diagnostics_.setState([this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    status.add("avoidance state", toString(state_));
    status.add("goal active", active_);
    status.add("cmd_vel", moving_ ? "driving" : "silent");
    status.add("kinect points", obstacles_[kDepth].points.size());
    status.add("scan points", obstacles_[kScan].points.size());
    status.add("virtual scan points", obstacles_[kVirtualScan].points.size());
    if (!supervisor_) return;
    const PathFollower& follower = supervisor_->follower();
    status.add("path length left (m)", follower.hasPath() ? follower.track().length() - follower.progress() : 0.0);
    status.add("last command linear (m/s)", follower.lastCommand().linear);
    status.add("last command angular (rad/s)", follower.lastCommand().angular);
  });
  // Applies the load-time values at once; with a bad one nothing is advertised until it is fixed.
  live_ = std::make_unique<Live>(pnh_, diagnostics_, [this](const ParameterSource& s) { applyParameters(s); });
}

AvoidanceRos::~AvoidanceRos() {
  tf_listener_.reset();
  timer_.stop();
  if (server_) server_->shutdown();
}

void AvoidanceRos::applyParameters(const ParameterSource& source) {
  const SupervisorParams next = SupervisorParams::from(source);  // throws ParameterError
  const TrackerParams tracking = TrackerParams::from(source);    // throws ParameterError
  const double rate = source.get("rate", rate_);
  if (!(rate > 0.0) || !std::isfinite(rate)) throw ParameterError("rate must be > 0 Hz, got " + std::to_string(rate));
  const int failures = source.get("max_plan_failures", max_plan_failures_);
  if (failures < 1) throw ParameterError("max_plan_failures must be >= 1, got " + std::to_string(failures));
  const double obstacle_timeout = source.get("obstacle_timeout", obstacle_timeout_);
  if (!(obstacle_timeout > 0.0) || !std::isfinite(obstacle_timeout))
    throw ParameterError("obstacle_timeout must be > 0 s, got " + std::to_string(obstacle_timeout));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (supervisor_) {
      supervisor_->setParams(next);  // keeps the path and the state
    } else {
      supervisor_ = std::make_unique<AvoidanceSupervisor>(next);
    }
    for (ObstacleTracker& t : trackers_) t.setParams(tracking);  // keeps the tracks
    rate_ = rate;
    max_plan_failures_ = failures;
    obstacle_timeout_ = obstacle_timeout;
  }
  start();
}

void AvoidanceRos::start() {
  if (timer_) return;
  tf_listener_ = std::make_unique<ros_conv::TfWakeListener>(tf_buffer_, nh_, time_jumps_, [] {});
  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  blockers_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("path_blockers", 1);
  state_pub_ = pnh_.advertise<std_msgs::String>("state", 1, true);
  goal_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("move_base/current_goal", 1, true);
  goal_ended_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("move_base/goal_ended", 1);
  action_goal_pub_ = nh_.advertise<move_base_msgs::MoveBaseActionGoal>("move_base/goal", 1);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    publishState(AvoidanceState::kIdle);
    const auto dropped = [this](const sensor_msgs::LaserScan::ConstPtr&, const std::string& why, bool) {
      diagnostics_.droppedTf("a scan: " + why);
    };
    for (const Source s : {kScan, kVirtualScan}) {
      const auto ready = [this, s](const sensor_msgs::LaserScan::ConstPtr& scan,
                                   const geometry_msgs::TransformStamped& t) {
        storeObstacles(s, scanPoints(*scan, t), scan->header.stamp);  // called under the lock
      };
      scan_queues_[s - kScan] =
          std::make_unique<ScanQueue>(tf_buffer_, fixed_frame_, kScanQueue, kScanTfTimeout, ready, dropped);
    }
  }
  server_ = std::make_unique<Server>(nh_, "move_base", false);
  server_->registerGoalCallback([this] { onGoal(); });
  server_->registerPreemptCallback([this] { onPreempt(); });
  server_->start();
  path_sub_ = nh_.subscribe("plan_segments", 1, &AvoidanceRos::onPath, this);
  status_sub_ = nh_.subscribe("plan_status", 10, &AvoidanceRos::onPlanStatus, this);
  points_sub_ = nh_.subscribe("obstacle_points", 2, &AvoidanceRos::onPoints, this);
  using ScanCallback = boost::function<void(const sensor_msgs::LaserScan::ConstPtr&)>;
  scan_sub_ = nh_.subscribe<sensor_msgs::LaserScan>(
      "scan", 1, ScanCallback([this](const sensor_msgs::LaserScan::ConstPtr& m) { onScan(kScan, m); }));
  virtual_scan_sub_ = nh_.subscribe<sensor_msgs::LaserScan>(
      "virtual_scan", 1, ScanCallback([this](const sensor_msgs::LaserScan::ConstPtr& m) { onScan(kVirtualScan, m); }));
  simple_goal_sub_ = nh_.subscribe("move_base_simple/goal", 1, &AvoidanceRos::onSimpleGoal, this);
  timer_ = nh_.createTimer(ros::Duration(1.0 / rate_), &AvoidanceRos::onTimer, this);
}

SupervisorParams AvoidanceRos::params() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_ ? supervisor_->params() : SupervisorParams{};
}

AvoidanceState AvoidanceRos::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

bool AvoidanceRos::inFixedFrame(const std_msgs::Header& h, const char* what) {
  if (h.frame_id == fixed_frame_) return true;
  const std::string why = std::string(what) + " in frame '" + h.frame_id + "', expected '" + fixed_frame_ + "'";
  diagnostics_.droppedBadInput(why);
  ROS_WARN_THROTTLE(5.0, "%s: ignoring %s", name_.c_str(), why.c_str());
  return false;
}

void AvoidanceRos::onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg) {
  // As move_base does: the shortcut becomes an action goal, so it preempts and ends like any other.
  move_base_msgs::MoveBaseActionGoal goal;
  goal.header.stamp = ros::Time::now();
  goal.goal_id.stamp = goal.header.stamp;
  goal.goal.target_pose = *msg;
  action_goal_pub_.publish(goal);
}

void AvoidanceRos::onGoal() {
  const geometry_msgs::PoseStamped goal = server_->acceptNewGoal()->target_pose;  // preempts the old one
  const auto& p = goal.pose.position;
  const auto& q = goal.pose.orientation;
  if (goal.header.frame_id.empty() || !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(tf2::getYaw(q)) ||
      q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w < 1e-12) {
    diagnostics_.droppedBadInput("goal without a frame, with a non-finite position or no orientation");
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (active_) endGoalLocked();
    }
    server_->setAborted(move_base_msgs::MoveBaseResult(),
                        "bad goal: it needs a frame, a finite position and an orientation");
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // The robot brakes until the plan to the new goal arrives; the Planner replaces the old goal by itself.
    if (active_) supervisor_->cancel();
    action_mode_ = active_ = true;
    ++goal_seq_;
    goal_ = goal;
    have_goal_path_ = false;
    plan_failures_ = 0;
  }
  ROS_INFO("%s: new goal (%.2f, %.2f) in '%s'", name_.c_str(), p.x, p.y, goal.header.frame_id.c_str());
  goal_pub_.publish(goal);
}

void AvoidanceRos::onPreempt() {
  if (server_->isNewGoalAvailable()) return;  // onGoal follows and preempts the old goal
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (active_) endGoalLocked();
  }
  ROS_INFO("%s: goal cancelled: stopping", name_.c_str());
  server_->setPreempted(move_base_msgs::MoveBaseResult(), "cancelled");
}

void AvoidanceRos::endGoalLocked() {
  supervisor_->cancel();
  goalEndedLocked();
}

void AvoidanceRos::goalEndedLocked() {
  active_ = false;
  goal_ended_pub_.publish(goal_);
}

std::optional<PlanarPose> AvoidanceRos::goalInFixedFrame(std::string& why) const {
  if (!tf_buffer_.canTransform(fixed_frame_, goal_.header.frame_id, ros::Time(0), &why)) return std::nullopt;
  try {
    geometry_msgs::PoseStamped out;
    tf2::doTransform(goal_, out, tf_buffer_.lookupTransform(fixed_frame_, goal_.header.frame_id, ros::Time(0)));
    return PlanarPose{Point2(out.pose.position.x, out.pose.position.y), tf2::getYaw(out.pose.orientation)};
  } catch (const tf2::TransformException& e) {
    why = e.what();
    return std::nullopt;
  }
}

void AvoidanceRos::onPath(const LineArcPath::ConstPtr& msg) {
  if (!msg->pieces.empty() && !inFixedFrame(msg->header, "a path")) return;
  Path path;
  try {
    path = ros_conv::fromMsg(*msg);
  } catch (const std::exception& e) {
    diagnostics_.droppedBadInput(e.what());
    ROS_WARN_THROTTLE(5.0, "%s: ignoring a path: %s", name_.c_str(), e.what());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (action_mode_) {
    if (!active_ || path.empty()) return;  // a failed plan is reported on plan_status
    std::string why;
    const auto goal = goalInFixedFrame(why);
    if (!goal || (path.end() - goal->position).norm() > kGoalMatch) return;  // a plan to an earlier goal
    have_goal_path_ = true;
    plan_failures_ = 0;
  }
  if (path.empty() && supervisor_->follower().hasPath())
    ROS_DEBUG("%s: the planner found no path; keeping the previous one", name_.c_str());
  const double radius = supervisor_->params().robot_radius;
  if (!path.empty() && msg->clearance < radius - 1e-3)
    ROS_WARN_THROTTLE(10.0, "%s: the path passes obstacles at %.3f m, closer than robot_radius %.3f: is the "
                      "planner's robot_radius smaller?", name_.c_str(), msg->clearance, radius);
  supervisor_->setPath(path, msg->clearance);
}

void AvoidanceRos::onPlanStatus(const diagnostic_msgs::KeyValue::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  // Once a path is driven, the supervisor handles failed replans (keep the path, replan_timeout).
  if (!active_ || have_goal_path_ || msg->key == "ok") return;
  ++plan_failures_;
  last_plan_failure_ = msg->key + (msg->value.empty() ? "" : ": " + msg->value);
}

void AvoidanceRos::onPoints(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  diagnostics_.received();
  if (!time_jumps_.admit(msg->header.stamp, "obstacle_points")) return;  // sent before ROS time jumped back
  if (!inFixedFrame(msg->header, "obstacle points")) return;
  Points2 points;
  try {
    points = ros_conv::fromCloud(*msg);
  } catch (const std::exception& e) {
    diagnostics_.droppedBadInput(e.what());
    ROS_WARN_THROTTLE(5.0, "%s: ignoring obstacle points: %s", name_.c_str(), e.what());
    return;
  }
  // ~100k points a frame; the check and the tracker need one per obstacle_cell. Outside the lock: thinning_ is
  // used by this callback only, which roscpp never runs twice at once.
  points = thinning_.thin(points);
  bool react;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // A frame that puts something on the path is decided on at once, not at the next control tick (one older
    // than the frame held is not stored, so not decided on either).
    react = state_ == AvoidanceState::kFollowing && msg->header.stamp >= newest_[kDepth] &&
            supervisor_->pathBlockedBy(points);
    if (react)
      ROS_DEBUG("%s: depth frame %.3f (%zu points thinned) blocks the path within %.3f m: deciding at once",
                name_.c_str(), msg->header.stamp.toSec(), points.size(), supervisor_->checkRadius());
    storeObstacles(kDepth, std::move(points), msg->header.stamp);
  }
  if (react) controlStep();
}

void AvoidanceRos::publishBlockersLocked(const Point2& robot, const ros::Time& now) {
  // What stands around the robot, as the sensors see it now: the planner may not know it (a laser-only
  // obstacle, or one the world model has not stored yet) and would plan the same blocked path again.
  const SupervisorParams& p = supervisor_->params();
  const double reach = p.check_distance + kBlockerMargin, keep_out = p.robot_radius + p.margin;
  Points2 near;
  for (const Point2& q : supervisor_->staticObstacles()) {
    const double d = (q - robot).norm();
    if (d <= reach && d > keep_out) near.push_back(q);  // inside the robot's own disc: cannot be planned around
  }
  std::sort(near.begin(), near.end(),
            [&](const Point2& a, const Point2& b) { return (a - robot).squaredNorm() < (b - robot).squaredNorm(); });
  Points2 blockers = blocker_thinning_.thin(near);
  if (blockers.size() > kMaxBlockerPoints) blockers.resize(kMaxBlockerPoints);  // the nearest
  sendBlockersLocked(blockers, now);
}

void AvoidanceRos::sendBlockersLocked(const Points2& blockers, const ros::Time& now) {
  std_msgs::Header header;
  header.frame_id = fixed_frame_;
  header.stamp = now;
  blockers_pub_.publish(ros_conv::toCloud(blockers, header));
  blockers_sent_ = !blockers.empty();
}

std::string AvoidanceRos::blockersLocked() const {
  if (!supervisor_->pathBlocked()) return "none";
  static const char* const kNames[kSources] = {"obstacle_points", "scan", "virtual_scan"};
  std::string out;
  for (int s = 0; s < kSources; ++s)
    if (const auto b = supervisor_->blockerOnPath(obstacles_[s].points)) {
      char text[96];
      std::snprintf(text, sizeof(text), "%s(%.2f, %.2f) of %s", out.empty() ? "" : ", ", b->x(), b->y(), kNames[s]);
      out += text;
    }
  return out;
}

void AvoidanceRos::storeObstacles(Source source, Points2 points, const ros::Time& stamp) {
  // A frame older than the one stored (out of order) would replace newer points and restart the tracks.
  if (stamp < newest_[source]) return;
  newest_[source] = stamp;
  Points2 velocities = trackers_[source].update(points, time_jumps_.steady(stamp));
  for (const MovingPoint& m : trackers_[source].coasting()) {  // walkers this sensor has just lost sight of
    points.push_back(m.position);
    velocities.push_back(m.velocity);
  }
  obstacles_[source] = Obstacles{std::move(points), std::move(velocities), stamp};
}

void AvoidanceRos::onScan(Source source, const sensor_msgs::LaserScan::ConstPtr& msg) {
  if (!time_jumps_.admit(msg->header.stamp, source == kScan ? "scan" : "virtual_scan")) return;
  if (msg->header.frame_id.empty() || !(msg->angle_increment != 0.0) || !std::isfinite(msg->angle_min)) {
    diagnostics_.droppedBadInput("a scan without a frame or with bad angles");
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  scan_queues_[source - kScan]->push(msg, msg->header.frame_id, msg->header.stamp);
}

std::optional<PlanarPose> AvoidanceRos::robotPose() {
  // The latest pose tf has, without waiting: a control step never blocks a manager thread.
  std::string why;
  if (!tf_buffer_.canTransform(fixed_frame_, robot_frame_, ros::Time(0), &why)) {
    diagnostics_.droppedTf(why);
    ROS_WARN_THROTTLE(5.0, "%s: no transform %s -> %s (%s); stopping", name_.c_str(), fixed_frame_.c_str(),
                      robot_frame_.c_str(), why.c_str());
    return std::nullopt;
  }
  try {
    const auto t = tf_buffer_.lookupTransform(fixed_frame_, robot_frame_, ros::Time(0));
    PlanarPose p;
    p.position = Point2(t.transform.translation.x, t.transform.translation.y);
    p.yaw = tf2::getYaw(t.transform.rotation);
    if (isFinite(p.position) && std::isfinite(p.yaw)) return p;
    diagnostics_.droppedBadInput("the robot pose from tf is not finite");
    ROS_WARN_THROTTLE(5.0, "%s: the robot pose from tf is not finite; stopping", name_.c_str());
  } catch (const tf2::TransformException& e) {  // dropped from the buffer since canTransform
    diagnostics_.droppedTf(e.what());
  }
  return std::nullopt;
}

void AvoidanceRos::onTimer(const ros::TimerEvent&) { controlStep(); }

void AvoidanceRos::controlStep() {
  std::lock_guard<std::mutex> step_lock(step_mutex_);  // the timer's and a frame's step, one after the other
  const auto t0 = std::chrono::steady_clock::now();
  const std::optional<PlanarPose> pose = robotPose();
  const ros::Time now = ros::Time::now();
  geometry_msgs::Twist twist;
  bool publish = false;
  Outcome outcome;
  std::optional<move_base_msgs::MoveBaseFeedback> feedback;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& q : scan_queues_) q->process();  // transforms that came after the scan
    Points2 points, velocities;
    for (const Obstacles& o : obstacles_)
      if ((now - o.stamp).toSec() <= obstacle_timeout_) {
        points.insert(points.end(), o.points.begin(), o.points.end());
        velocities.insert(velocities.end(), o.velocities.begin(), o.velocities.end());
      }
    supervisor_->setObstacles(points, velocities);

    if (active_) {
      std::string why;
      const auto goal = goalInFixedFrame(why);
      // Until tf places the goal no yaw is set; the Planner cannot place it either and reports that.
      if (goal) supervisor_->setGoalYaw(goal->yaw);
    }
    if (pose) {
      const SupervisorOutput out = supervisor_->update(*pose, time_jumps_.steady(now));
      twist.linear.x = out.command.linear;
      twist.angular.z = out.command.angular;
      if (out.request_replan) {
        ROS_INFO("%s: path blocked at (%.2f, %.2f): stopped, waiting for the planner's next plan", name_.c_str(),
                 pose->position.x(), pose->position.y());
        publishBlockersLocked(pose->position, now);
      }
      // The path it stopped on is clear again: so is the planner's world.
      if (out.blocker_gone && blockers_sent_) sendBlockersLocked({}, now);
      if (out.state != state_) {
        publishState(out.state);
        const PlanOutcome brake = supervisor_->walkerOutcome(0.0),
                          drive = supervisor_->walkerOutcome(supervisor_->driveOnTime());
        ROS_DEBUG("%s: at (%.2f, %.2f): static obstacle on the path: %s; walker conflict in %.2f s braking (slack "
                  "%.2f m), %.2f s driving on (slack %.2f m)",
                  name_.c_str(), pose->position.x(), pose->position.y(), blockersLocked().c_str(), brake.conflict,
                  brake.slack, drive.conflict, drive.slack);
      }
    }
    if (active_) {
      outcome.goal = goal_seq_;
      if (state_ == AvoidanceState::kDone && have_goal_path_) {
        outcome.kind = Outcome::kSucceeded;
        goalEndedLocked();  // the supervisor brakes the last of the turn to a stop in done
      } else if (state_ == AvoidanceState::kFailed) {
        outcome = Outcome{Outcome::kAborted, "timeout: blocked without a new plan for replan_timeout", goal_seq_};
        endGoalLocked();
      } else if (!have_goal_path_ && plan_failures_ >= max_plan_failures_) {
        const bool in_collision = last_plan_failure_.rfind("start_in_collision", 0) == 0;
        outcome = Outcome{Outcome::kAborted,
                          std::string(in_collision ? "start in collision" : "no path") + " after " +
                              std::to_string(plan_failures_) + " plans (" + last_plan_failure_ + ")",
                          goal_seq_};
        endGoalLocked();
      } else if (pose) {
        feedback.emplace();
        feedback->base_position.header.frame_id = fixed_frame_;
        feedback->base_position.header.stamp = now;
        feedback->base_position.pose.position.x = pose->position.x();
        feedback->base_position.pose.position.y = pose->position.y();
        tf2::Quaternion q;
        q.setRPY(0.0, 0.0, pose->yaw);
        feedback->base_position.pose.orientation = tf2::toMsg(q);
      }
    }
    // Silent unless driving: a stop is announced by one zero, then teleop or a twist mux may take over.
    const bool moving = !isZero(twist);
    publish = moving || moving_;
    moving_ = moving;
  }
  if (publish) cmd_pub_.publish(twist);
  if (feedback) server_->publishFeedback(*feedback);
  if (outcome.kind != Outcome::kNone) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (outcome.goal != goal_seq_) outcome.kind = Outcome::kNone;  // a new goal came in between
    }
    if (outcome.kind == Outcome::kSucceeded) {
      ROS_INFO("%s: goal reached", name_.c_str());
      server_->setSucceeded(move_base_msgs::MoveBaseResult(), "goal reached");
    } else if (outcome.kind == Outcome::kAborted) {
      ROS_WARN("%s: goal aborted: %s", name_.c_str(), outcome.text.c_str());
      server_->setAborted(move_base_msgs::MoveBaseResult(), outcome.text);
    }
  }
  if (pose) {
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    diagnostics_.processed(ms);
    ROS_DEBUG_THROTTLE(1.0, "%s: control step %.1f ms at (%.2f, %.2f, %.2f rad): %s, cmd (%.2f m/s, %.2f rad/s)",
                       name_.c_str(), ms, pose->position.x(), pose->position.y(), pose->yaw, toString(state_).c_str(),
                       twist.linear.x, twist.angular.z);
  }
}

void AvoidanceRos::publishState(AvoidanceState s) {
  if (s == AvoidanceState::kFailed)
    ROS_WARN("%s: no new plan within ~replan_timeout while blocked: giving up until a new path arrives", name_.c_str());
  if (s != state_) ROS_INFO("%s: state %s -> %s", name_.c_str(), toString(state_).c_str(), toString(s).c_str());
  state_ = s;
  std_msgs::String msg;
  msg.data = toString(s);
  state_pub_.publish(msg);
}

}  // namespace depth_polygon_nav
