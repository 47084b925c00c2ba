#include "depth_polygon_nav/ros/avoidance_ros.hpp"

#include <actionlib_msgs/GoalID.h>
#include <geometry_msgs/Twist.h>
#include <std_msgs/String.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "depth_polygon_nav/avoidance/path_blockers.hpp"
#include "depth_polygon_nav/grid/planar_scan.hpp"
#include "depth_polygon_nav/planning/blocker_polygons.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/grid_conversions.hpp"
#include "depth_polygon_nav/ros/planner_conversions.hpp"

namespace depth_polygon_nav {

namespace {
constexpr double kScanTfTimeout = 0.5;  // s a scan may wait for its transform
constexpr size_t kScanQueue = 3;

/// The scan's geometry and ranges, checked (throws InputError naming what is wrong).
PlanarScan checkedScan(const sensor_msgs::LaserScan& msg) {
  PlanarScan scan = ros_conv::fromMsg(msg);
  scan.validate();
  return scan;
}

bool validGoal(const geometry_msgs::PoseStamped& goal) {
  const auto& p = goal.pose.position;
  const auto& q = goal.pose.orientation;
  return !goal.header.frame_id.empty() && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(tf2::getYaw(q)) &&
         q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w >= 1e-12;
}

move_base_msgs::MoveBaseFeedback feedbackAt(const PlanarPose& pose, const std::string& frame, const ros::Time& now) {
  move_base_msgs::MoveBaseFeedback f;
  f.base_position.header.frame_id = frame;
  f.base_position.header.stamp = now;
  f.base_position.pose.position.x = pose.position.x();
  f.base_position.pose.position.y = pose.position.y();
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, pose.yaw);
  f.base_position.pose.orientation = tf2::toMsg(q);
  return f;
}

bool isZero(const VelocityCommand& c) { return c.linear == 0.0 && c.angular == 0.0; }
}  // namespace

AvoidanceRos::AvoidanceRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), diagnostics_(nh, pnh, name, pnh.param("expected_rate", 0.0)) {
  time_jumps_.onJump([this] {
    tf_buffer_.clear();
    const ros::Time now = ros::Time::now();
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& q : scan_queues_)
      if (q) q->clear();
    sources_.resetTime(now.toSec());
  });
  pnh_.param<std::string>("fixed_frame", fixed_frame_, "odom");
  pnh_.param<std::string>("robot_frame", robot_frame_, "base_footprint");
  pnh_.param("check_virtual_scan", check_virtual_scan_, false);
  sources_.setMemory(kMemory);

  // The cfg's names start from what the parameter server says, then every change goes through from().
  const SupervisorParams defaults;
  using Live = LiveParameters<AvoidanceConfig>;
  Live::seed(pnh_, "max_linear", defaults.follower.max_linear);
  Live::seed(pnh_, "max_angular", defaults.follower.max_angular);
  Live::seed(pnh_, "max_linear_accel", defaults.follower.max_linear_accel);
  Live::seed(pnh_, "max_angular_accel", defaults.follower.max_angular_accel);
  Live::seed(pnh_, "lookahead", defaults.follower.lookahead);
  Live::seed(pnh_, "corner_cut", defaults.follower.corner_cut);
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
  const TrackerParams tracker_defaults;
  Live::seed(pnh_, "tracker_cell_size", tracker_defaults.cell_size);
  Live::seed(pnh_, "tracker_min_speed", tracker_defaults.min_speed);
  Live::seed(pnh_, "tracker_max_object_size", tracker_defaults.max_object_size);
  Live::seed(pnh_, "xy_goal_tolerance", pnh_.param("goal_tolerance", defaults.follower.goal_tolerance));
  Live::seed(pnh_, "yaw_goal_tolerance", defaults.yaw_goal_tolerance);
  diagnostics_.setState([this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    status.add("avoidance state", toString(state_));
    status.add("goal active", goals_.active());
    status.add("goal", toString(goals_.phase()) + (goals_.id().empty() ? "" : " (" + goals_.id() + ")"));
    status.add("cmd_vel", moving_ ? "driving" : "silent");
    status.add("kinect points", sources_.points(kDepth).size());
    status.add("scan points", sources_.points(kScan).size());
    status.add("virtual scan points", sources_.points(kVirtualScan).size());
    status.add("stored points near the robot", sources_.points(kMemory).size());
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
  server_.reset();  // before the members its callbacks use
}

void AvoidanceRos::applyParameters(const ParameterSource& source) {
  const SupervisorParams next = SupervisorParams::from(source);  // throws ParameterError
  const TrackerParams tracking = TrackerParams::from(source);    // throws ParameterError
  const double rate = source.get("rate", rate_);
  if (!(rate > 0.0) || !std::isfinite(rate)) throw ParameterError("rate must be > 0 Hz, got " + std::to_string(rate));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const int failures = GoalLifecycle::maxPlanFailuresFrom(source, goals_.maxPlanFailures());
    const std::vector<double> timeouts = sources_.timeoutsFrom(source);  // all checked before any is applied
    if (supervisor_) {
      supervisor_->setParams(next);  // keeps the path and the state
    } else {
      supervisor_ = std::make_unique<AvoidanceSupervisor>(next);
    }
    sources_.setTrackerParams(tracking);  // keeps the tracks
    rate_ = rate;
    goals_.setMaxPlanFailures(failures);
    sources_.setTimeouts(timeouts);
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
  planner_goal_pub_ = nh_.advertise<move_base_msgs::MoveBaseActionGoal>("move_base/accepted_goal", 1, true);
  goal_ended_pub_ = nh_.advertise<actionlib_msgs::GoalID>("move_base/goal_ended", 5);
  action_goal_pub_ = nh_.advertise<move_base_msgs::MoveBaseActionGoal>("move_base/goal", 1);
  makeScanQueues();
  server_ = std::make_unique<Server>(
      nh_, "move_base", [this](GoalHandle h) { onGoal(h); }, [this](GoalHandle h) { onCancel(h); }, false);
  server_->start();
  path_sub_ = nh_.subscribe("plan_segments", 1, &AvoidanceRos::onPath, this);
  status_sub_ = nh_.subscribe("plan_status", 10, &AvoidanceRos::onPlanStatus, this);
  points_sub_ = nh_.subscribe("obstacle_points", 2, &AvoidanceRos::onPoints, this);
  world_points_sub_ = nh_.subscribe("world_points", 1, &AvoidanceRos::onWorldPoints, this);
  using ScanCallback = boost::function<void(const sensor_msgs::LaserScan::ConstPtr&)>;
  scan_sub_ = nh_.subscribe<sensor_msgs::LaserScan>(
      "scan", 1, ScanCallback([this](const sensor_msgs::LaserScan::ConstPtr& m) { onScan(kScan, m); }));
  if (check_virtual_scan_)
    virtual_scan_sub_ = nh_.subscribe<sensor_msgs::LaserScan>(
        "virtual_scan", 1,
        ScanCallback([this](const sensor_msgs::LaserScan::ConstPtr& m) { onScan(kVirtualScan, m); }));
  simple_goal_sub_ = nh_.subscribe("move_base_simple/goal", 1, &AvoidanceRos::onSimpleGoal, this);
  timer_ = nh_.createTimer(ros::Duration(1.0 / rate_), &AvoidanceRos::onTimer, this);
}

void AvoidanceRos::makeScanQueues() {
  std::lock_guard<std::mutex> lock(mutex_);
  publishState(AvoidanceState::kIdle);
  const auto dropped = [this](const sensor_msgs::LaserScan::ConstPtr&, const std::string& why, bool) {
    diagnostics_.droppedTf("a scan: " + why);
  };
  for (const Source s : {kScan, kVirtualScan}) {
    const auto ready = [this, s](const sensor_msgs::LaserScan::ConstPtr& scan,
                                 const geometry_msgs::TransformStamped& t) { storeScan(s, *scan, t); };
    scan_queues_[s - kScan] =
        std::make_unique<ScanQueue>(tf_buffer_, fixed_frame_, kScanQueue, kScanTfTimeout, ready, dropped);
  }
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
  // As move_base does: the shortcut becomes an action goal (the server gives it an id), so it preempts and ends
  // like any other.
  move_base_msgs::MoveBaseActionGoal goal;
  goal.header.stamp = ros::Time::now();
  goal.goal_id.stamp = goal.header.stamp;
  goal.goal.target_pose = *msg;
  action_goal_pub_.publish(goal);
}

void AvoidanceRos::onGoal(GoalHandle handle) {
  handle.setAccepted();
  const geometry_msgs::PoseStamped goal = handle.getGoal()->target_pose;
  const actionlib_msgs::GoalID id = handle.getGoalID();  // the handle's calls take the server's lock: not under ours
  const bool valid = validGoal(goal);
  if (!valid) diagnostics_.droppedBadInput("goal without a frame, with a non-finite position or no orientation");
  std::vector<Ending> endings;
  move_base_msgs::MoveBaseActionGoal to_planner;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // The robot brakes until the plan to the new goal arrives.
    if (const auto previous = goals_.accept(id.id)) endings.push_back(endingLocked(*previous, handle_));
    handle_ = handle;
    goal_ = goal;
    to_planner.header.stamp = ros::Time::now();
    to_planner.goal_id = id;
    to_planner.goal_id.id = goals_.id();
    to_planner.goal.target_pose = goal;
    if (!valid)
      endings.push_back(
          endingLocked(*goals_.abort("bad goal: it needs a frame, a finite position and an orientation"), handle));
  }
  for (Ending& e : endings) report(e);
  if (!valid) return;
  ROS_INFO("%s: new goal '%s' (%.2f, %.2f) in '%s'", name_.c_str(), to_planner.goal_id.id.c_str(), goal.pose.position.x,
           goal.pose.position.y, goal.header.frame_id.c_str());
  goal_pub_.publish(goal);
  planner_goal_pub_.publish(to_planner);
}

void AvoidanceRos::onCancel(GoalHandle handle) {
  const std::string id = handle.getGoalID().id;
  std::optional<Ending> ending;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (id == goals_.id())
      if (const auto o = goals_.cancel()) ending = endingLocked(*o, handle_);
  }
  if (!ending) return;  // it had ended already
  ROS_INFO("%s: goal cancelled: stopping", name_.c_str());
  report(*ending);
}

AvoidanceRos::Ending AvoidanceRos::endingLocked(const GoalOutcome& outcome, const GoalHandle& handle) {
  if (outcome.phase != GoalPhase::kSucceeded) supervisor_->cancel();  // reached: it brakes the turn's end itself
  actionlib_msgs::GoalID id;
  id.id = outcome.goal_id;
  id.stamp = ros::Time::now();
  goal_ended_pub_.publish(id);
  return Ending{outcome, handle};
}

void AvoidanceRos::report(Ending& e) {
  const move_base_msgs::MoveBaseResult result;
  switch (e.outcome.phase) {
    case GoalPhase::kSucceeded:
      ROS_INFO("%s: goal reached", name_.c_str());
      e.handle.setSucceeded(result, e.outcome.reason);
      break;
    case GoalPhase::kAborted:
      ROS_WARN("%s: goal aborted: %s", name_.c_str(), e.outcome.reason.c_str());
      e.handle.setAborted(result, e.outcome.reason);
      break;
    default:
      e.handle.setCanceled(result, e.outcome.reason);  // PREEMPTED for an active goal
      break;
  }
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
  if (!goals_.admitPath(msg->goal_id, path.empty())) return;  // another goal's, or a failed plan (plan_status)
  if (path.empty() && supervisor_->follower().hasPath())
    ROS_DEBUG("%s: the planner found no path; keeping the previous one", name_.c_str());
  const double radius = supervisor_->params().robot_radius;
  if (!path.empty() && msg->clearance < radius - 1e-3)
    ROS_WARN_THROTTLE(10.0,
                      "%s: the path passes obstacles at %.3f m, closer than robot_radius %.3f: is the "
                      "planner's robot_radius smaller?",
                      name_.c_str(), msg->clearance, radius);
  supervisor_->setPath(path, msg->clearance);
}

void AvoidanceRos::onPlanStatus(const PlanStatusStamped::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  goals_.onPlanStatus(msg->goal_id, msg->status, msg->message);
}

void AvoidanceRos::onPoints(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  const auto cpu = diagnostics_.cpuScope();  // thinning ~100k points a frame is the bulk of this nodelet's work
  diagnostics_.received();
  if (!time_jumps_.admit(msg->header.stamp, "obstacle_points")) return;  // sent before ROS time jumped back
  std::optional<Points2> read = readCloud(*msg, "obstacle points");
  if (!read) return;
  // ~100k points a frame; the check and the tracker need one per obstacle_cell. Outside the lock: thinning_ is
  // used by this callback only, which roscpp never runs twice at once.
  Points2 points = thinning_.thin(*read);
  const double stamp = msg->header.stamp.toSec();
  bool react;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // A frame that puts something on the path is decided on at once, not at the next control tick (one out of
    // order is not stored, so not decided on either).
    react =
        state_ == AvoidanceState::kFollowing && sources_.inOrder(kDepth, stamp) && supervisor_->pathBlockedBy(points);
    if (react)
      ROS_DEBUG("%s: depth frame %.3f (%zu points thinned) blocks the path within %.3f m: deciding at once",
                name_.c_str(), stamp, points.size(), supervisor_->checkRadius());
    sources_.store(kDepth, std::move(points), stamp, time_jumps_.steady(msg->header.stamp));
  }
  if (react) controlStep();
}

std::optional<Points2> AvoidanceRos::readCloud(const sensor_msgs::PointCloud2& msg, const char* what) {
  if (!inFixedFrame(msg.header, what)) return std::nullopt;
  try {
    return ros_conv::fromCloud(msg);
  } catch (const std::exception& e) {
    diagnostics_.droppedBadInput(std::string(what) + ": " + e.what());
    ROS_WARN_THROTTLE(5.0, "%s: ignoring %s: %s", name_.c_str(), what, e.what());
    return std::nullopt;
  }
}

void AvoidanceRos::onWorldPoints(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  const auto cpu = diagnostics_.cpuScope();
  if (!time_jumps_.admit(msg->header.stamp, "world_points")) return;
  const std::optional<PlanarPose> pose = robotPose();
  if (!pose) return;
  std::optional<Points2> read = readCloud(*msg, "world points");
  if (!read) return;
  double reach;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const SupervisorParams& p = supervisor_->params();
    reach = p.check_distance + p.robot_radius + p.margin + kMemorySlack;
  }
  // The map holds up to 200k points; the check needs the few around the robot, one per obstacle cell.
  Points2 near;
  for (const Point2& q : *read)
    if ((q - pose->position).squaredNorm() <= reach * reach) near.push_back(q);
  near = memory_thinning_.thin(near);
  std::lock_guard<std::mutex> lock(mutex_);
  sources_.store(kMemory, std::move(near), msg->header.stamp.toSec(), time_jumps_.steady(msg->header.stamp));
}

void AvoidanceRos::publishBlockersLocked(const Point2& robot, const ros::Time& now) {
  const SupervisorParams& p = supervisor_->params();
  sendBlockersLocked(pathBlockers(supervisor_->staticObstacles(), robot, p.robot_radius + p.margin,
                                  p.check_distance + kBlockerMargin, blocker_thinning_, kMaxBlockerPoints),
                     now);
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
  std::string out;
  for (size_t s = 0; s < sources_.size(); ++s)
    if (const auto b = supervisor_->blockerOnPath(sources_.points(s))) {
      char text[96];
      std::snprintf(text, sizeof(text), "%s(%.2f, %.2f) of %s", out.empty() ? "" : ", ", b->x(), b->y(),
                    sources_.name(s).c_str());
      out += text;
    }
  return out;
}

void AvoidanceRos::onScan(Source source, const sensor_msgs::LaserScan::ConstPtr& msg) {
  if (!time_jumps_.admit(msg->header.stamp, source == kScan ? "scan" : "virtual_scan")) return;
  try {
    if (msg->header.frame_id.empty()) throw InputError("no frame");
    checkedScan(*msg);
  } catch (const std::exception& e) {
    diagnostics_.droppedBadInput(std::string(source == kScan ? "scan: " : "virtual_scan: ") + e.what());
    ROS_WARN_THROTTLE(5.0, "%s: ignoring a scan: %s", name_.c_str(), e.what());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  scan_queues_[source - kScan]->push(msg, msg->header.frame_id, msg->header.stamp);
}

void AvoidanceRos::storeScan(Source source, const sensor_msgs::LaserScan& scan,
                             const geometry_msgs::TransformStamped& t) {
  // Called under the lock by the scan queue; the scan was checked when it came.
  const Points2 hits = scanHits(checkedScan(scan), ros_conv::toScanPose(ros_conv::toEigen(t.transform)));
  sources_.store(source, hits, scan.header.stamp.toSec(), time_jumps_.steady(scan.header.stamp));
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
  const auto cpu = diagnostics_.cpuScope();
  const auto t0 = std::chrono::steady_clock::now();
  const std::optional<PlanarPose> pose = robotPose();
  Step step;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    step = stepLocked(pose, ros::Time::now());
  }
  publishStep(step);
  if (!pose) return;
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  diagnostics_.processed(ms);
  ROS_DEBUG_THROTTLE(1.0, "%s: control step %.1f ms at (%.2f, %.2f, %.2f rad): %s, cmd (%.2f m/s, %.2f rad/s)",
                     name_.c_str(), ms, pose->position.x(), pose->position.y(), pose->yaw, toString(state()).c_str(),
                     step.command.linear, step.command.angular);
}

AvoidanceRos::Step AvoidanceRos::stepLocked(const std::optional<PlanarPose>& pose, const ros::Time& now) {
  Step step;
  for (auto& q : scan_queues_) q->process();  // transforms that came after the scan
  const ObstacleSources::Merged obstacles = sources_.merge(now.toSec());
  supervisor_->setObstacles(obstacles.points, obstacles.velocities);
  if (goals_.active()) {
    std::string why;
    // Until tf places the goal no yaw is set; the Planner cannot place it either and reports that.
    if (const auto goal = goalInFixedFrame(why)) supervisor_->setGoalYaw(goal->yaw);
  }
  if (pose) step.command = superviseLocked(*pose, now);
  if (const auto outcome = goals_.update(state_)) {
    step.endings.push_back(endingLocked(*outcome, handle_));
  } else if (goals_.active() && pose) {
    step.feedback = feedbackAt(*pose, fixed_frame_, now);
    step.handle = handle_;
  }
  // Silent unless driving: a stop is announced by one zero, then teleop or a twist mux may take over.
  const bool moving = !isZero(step.command);
  step.publish = moving || moving_;
  moving_ = moving;
  return step;
}

VelocityCommand AvoidanceRos::superviseLocked(const PlanarPose& pose, const ros::Time& now) {
  const SupervisorOutput out = supervisor_->update(pose, time_jumps_.steady(now));
  if (out.request_replan) {
    ROS_INFO("%s: path blocked at (%.2f, %.2f): stopped, waiting for the planner's next plan", name_.c_str(),
             pose.position.x(), pose.position.y());
    publishBlockersLocked(pose.position, now);
  }
  // The path it stopped on is clear again: so is the planner's world.
  if (out.blocker_gone && blockers_sent_) sendBlockersLocked({}, now);
  if (out.state != state_) {
    publishState(out.state);
    const PlanOutcome brake = supervisor_->walkerOutcome(0.0),
                      drive = supervisor_->walkerOutcome(supervisor_->driveOnTime());
    Point2 at = Point2::Zero(), velocity = Point2::Zero();
    double turn = std::numeric_limits<double>::infinity();
    for (const MovingPoint& m : supervisor_->walkers()) {
      at += m.position;
      velocity += m.velocity;
      turn = std::min(turn, m.turn_after);
    }
    const double n = std::max<size_t>(1, supervisor_->walkers().size());
    ROS_DEBUG(
        "%s: at (%.2f, %.2f): static obstacle on the path: %s; walker conflict in %.2f s braking (slack "
        "%.2f m), %.2f s driving on (slack %.2f m); %zu walker cells about (%.2f, %.2f) at (%.2f, %.2f) m/s, "
        "turning after %.2f m",
        name_.c_str(), pose.position.x(), pose.position.y(), blockersLocked().c_str(), brake.conflict, brake.slack,
        drive.conflict, drive.slack, supervisor_->walkers().size(), at.x() / n, at.y() / n, velocity.x() / n,
        velocity.y() / n, turn);
  }
  return out.command;
}

void AvoidanceRos::publishStep(Step& step) {
  if (step.publish) {
    geometry_msgs::Twist twist;
    twist.linear.x = step.command.linear;
    twist.angular.z = step.command.angular;
    cmd_pub_.publish(twist);
  }
  if (step.feedback) step.handle.publishFeedback(*step.feedback);
  for (Ending& e : step.endings) report(e);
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
