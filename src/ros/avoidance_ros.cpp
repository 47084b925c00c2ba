#include "depth_polygon_nav/ros/avoidance_ros.hpp"

#include <geometry_msgs/Twist.h>
#include <std_msgs/String.h>
#include <tf2/utils.h>

#include <chrono>
#include <cmath>

#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/planner_conversions.hpp"

namespace depth_polygon_nav {

AvoidanceRos::AvoidanceRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), diagnostics_(nh, pnh, name, pnh.param("expected_rate", 0.0)) {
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
  diagnostics_.setState([this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    status.add("avoidance state", toString(state_));
    if (!supervisor_) return;
    const PathFollower& follower = supervisor_->follower();
    status.add("path length left (m)", follower.hasPath() ? follower.track().length() - follower.progress() : 0.0);
    status.add("last command linear (m/s)", follower.lastCommand().linear);
    status.add("last command angular (rad/s)", follower.lastCommand().angular);
  });
  // Applies the load-time values at once; with a bad one nothing is advertised until it is fixed.
  live_ = std::make_unique<Live>(pnh_, diagnostics_, [this](const ParameterSource& s) { applyParameters(s); });
}

void AvoidanceRos::applyParameters(const ParameterSource& source) {
  const SupervisorParams next = SupervisorParams::from(source);  // throws ParameterError
  const double rate = source.get("rate", rate_);
  if (!(rate > 0.0) || !std::isfinite(rate))
    throw ParameterError("rate must be > 0 Hz, got " + std::to_string(rate));
  std::lock_guard<std::mutex> lock(mutex_);
  if (supervisor_) {
    supervisor_->setParams(next);  // keeps the path and the state
  } else {
    supervisor_ = std::make_unique<AvoidanceSupervisor>(next);
  }
  rate_ = rate;
  start();
}

void AvoidanceRos::start() {
  if (timer_) return;
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, nh_);
  cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("cmd_vel", 1);
  state_pub_ = pnh_.advertise<std_msgs::String>("state", 1, true);
  publishState(AvoidanceState::kIdle);
  path_sub_ = nh_.subscribe("plan_segments", 1, &AvoidanceRos::onPath, this);
  points_sub_ = nh_.subscribe("obstacle_points", 1, &AvoidanceRos::onPoints, this);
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

bool AvoidanceRos::inWorld(const std_msgs::Header& h, const char* what) {
  if (h.frame_id == fixed_frame_) return true;
  const std::string why = std::string(what) + " in frame '" + h.frame_id + "', expected '" + fixed_frame_ + "'";
  diagnostics_.droppedBadInput(why);
  ROS_WARN_THROTTLE(5.0, "%s: ignoring %s", name_.c_str(), why.c_str());
  return false;
}

void AvoidanceRos::onPath(const LineArcPath::ConstPtr& msg) {
  if (!msg->pieces.empty() && !inWorld(msg->header, "a path")) return;
  Path path;
  try {
    path = ros_conv::fromMsg(*msg);
  } catch (const std::exception& e) {
    diagnostics_.droppedBadInput(e.what());
    ROS_WARN_THROTTLE(5.0, "%s: ignoring a path: %s", name_.c_str(), e.what());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (path.empty() && supervisor_->follower().hasPath())
    ROS_DEBUG("%s: the planner found no path; keeping the previous one", name_.c_str());
  supervisor_->setPath(path);
}

void AvoidanceRos::onPoints(const sensor_msgs::PointCloud2::ConstPtr& msg) {
  diagnostics_.received();
  if (!inWorld(msg->header, "obstacle points")) return;
  Points2 points;
  try {
    points = ros_conv::fromCloud(*msg);
  } catch (const std::exception& e) {
    diagnostics_.droppedBadInput(e.what());
    ROS_WARN_THROTTLE(5.0, "%s: ignoring obstacle points: %s", name_.c_str(), e.what());
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  supervisor_->setObstacles(points);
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

void AvoidanceRos::onTimer(const ros::TimerEvent&) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::optional<PlanarPose> pose = robotPose();
  geometry_msgs::Twist twist;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (pose) {
      const SupervisorOutput out = supervisor_->update(*pose, ros::Time::now().toSec());
      twist.linear.x = out.command.linear;
      twist.angular.z = out.command.angular;
      if (out.request_replan)
        ROS_INFO("%s: path blocked at (%.2f, %.2f): stopped, waiting for the planner's next plan", name_.c_str(),
                 pose->position.x(), pose->position.y());
      if (out.state != state_) publishState(out.state);
      if (out.state == AvoidanceState::kIdle) ROS_WARN_THROTTLE(10.0, "%s: no path yet; holding still", name_.c_str());
    }
  }
  cmd_pub_.publish(twist);
  if (pose)
    diagnostics_.processed(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
}

void AvoidanceRos::publishState(AvoidanceState s) {
  if (s == AvoidanceState::kFailed)
    ROS_WARN("%s: no new plan within ~replan_timeout while blocked: giving up until a new path arrives",
             name_.c_str());
  if (s != state_) ROS_INFO("%s: state %s -> %s", name_.c_str(), toString(state_).c_str(), toString(s).c_str());
  state_ = s;
  std_msgs::String msg;
  msg.data = toString(s);
  state_pub_.publish(msg);
}

}  // namespace depth_polygon_nav
