// Avoidance nodelet (thesis 4.4.5): drives the Planner's line/arc path with the AvoidanceSupervisor, checking
// it against the obstacle points of the current depth frame; stops in front of a blockage and waits for the
// Planner's next plan, or drives the old path on once the blockage has gone.
//
// Replanning: the Planner already replans from the robot's tf pose on every new polygons message, i.e. each
// time the world model has been rebuilt from a new frame. So this nodelet calls nothing: after a stop it
// waits for that next plan_segments message (no service round trip, no goal bookkeeping here, and nothing
// that blocks a manager thread). An empty plan (the Planner found none, e.g. a person stands in the way) is
// not a new plan: the old path is kept and driven again once it is clear for ~clear_time.
//
// Subscribes: plan_segments (LineArcPath), obstacle_points (PointCloud2, world frame), tf world -> robot
// Publishes:  cmd_vel (geometry_msgs/Twist) at ~rate, ~state (std_msgs/String, latched, on change)
// Parameters: ~rate (Hz), ~world_frame, ~robot_frame, and the supervisor's (core/avoidance_supervisor.hpp):
//             ~lookahead, ~max_linear, ~max_angular, ~max_linear_accel, ~max_angular_accel, ~goal_tolerance,
//             ~rotate_in_place_angle, ~robot_radius, ~margin, ~check_distance, ~clear_time, ~replan_timeout, ...
#include <geometry_msgs/Twist.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2/utils.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <mutex>
#include <optional>

#include "depth_polygon_nav/LineArcPath.h"
#include "depth_polygon_nav/avoidance/avoidance_supervisor.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/ros/planner_conversions.hpp"
#include "depth_polygon_nav/ros/ros_parameter_source.hpp"

namespace depth_polygon_nav {

class AvoidanceNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    world_frame_ = pnh.param<std::string>("world_frame", "world");
    robot_frame_ = pnh.param<std::string>("robot_frame", "base_footprint");
    double rate = pnh.param("rate", 10.0);
    if (!(rate > 0.0) || !std::isfinite(rate)) {
      NODELET_ERROR("~rate must be > 0 Hz, got %g; using 10", rate);
      rate = 10.0;
    }
    try {
      supervisor_ = std::make_unique<AvoidanceSupervisor>(supervisorParamsFrom(RosParameterSource(pnh)));
    } catch (const std::exception& e) {
      NODELET_ERROR("%s; using the default avoidance parameters", e.what());
      supervisor_ = std::make_unique<AvoidanceSupervisor>();
    }
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, nh);
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    state_pub_ = pnh.advertise<std_msgs::String>("state", 1, true);
    publishState(AvoidanceState::idle);
    path_sub_ = nh.subscribe("plan_segments", 1, &AvoidanceNodelet::onPath, this);
    points_sub_ = nh.subscribe("obstacle_points", 1, &AvoidanceNodelet::onPoints, this);
    timer_ = nh.createTimer(ros::Duration(1.0 / rate), &AvoidanceNodelet::onTimer, this);
  }

  bool inWorld(const std_msgs::Header& h, const char* what) {
    if (h.frame_id == world_frame_) return true;
    NODELET_WARN_THROTTLE(5.0, "ignoring %s in frame '%s': expected '%s'", what, h.frame_id.c_str(),
                          world_frame_.c_str());
    return false;
  }

  void onPath(const LineArcPath::ConstPtr& msg) {
    if (!msg->pieces.empty() && !inWorld(msg->header, "a path")) return;
    Path path;
    try {
      path = ros_conv::fromMsg(*msg);
    } catch (const std::exception& e) {
      NODELET_WARN_THROTTLE(5.0, "ignoring a path: %s", e.what());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (path.empty() && supervisor_->follower().hasPath())
      NODELET_DEBUG("the planner found no path; keeping the previous one");
    supervisor_->setPath(path);
  }

  void onPoints(const sensor_msgs::PointCloud2::ConstPtr& msg) {
    if (!inWorld(msg->header, "obstacle points")) return;
    Points2 points;
    try {
      points = ros_conv::fromCloud(*msg);
    } catch (const std::exception& e) {
      NODELET_WARN_THROTTLE(5.0, "ignoring obstacle points: %s", e.what());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    supervisor_->setObstacles(points);
  }

  std::optional<PlanarPose> robotPose() {
    try {
      const auto t = tf_buffer_.lookupTransform(world_frame_, robot_frame_, ros::Time(0));
      PlanarPose p;
      p.position = Point2(t.transform.translation.x, t.transform.translation.y);
      p.yaw = tf2::getYaw(t.transform.rotation);
      if (isFinite(p.position) && std::isfinite(p.yaw)) return p;
      NODELET_WARN_THROTTLE(5.0, "the robot pose from tf is not finite; stopping");
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(5.0, "no transform %s -> %s (%s); stopping", world_frame_.c_str(), robot_frame_.c_str(),
                            e.what());
    }
    return std::nullopt;
  }

  void onTimer(const ros::TimerEvent&) {
    const std::optional<PlanarPose> pose = robotPose();
    geometry_msgs::Twist twist;
    std::lock_guard<std::mutex> lock(mutex_);
    if (pose) {
      const SupervisorOutput out = supervisor_->update(*pose, ros::Time::now().toSec());
      twist.linear.x = out.command.linear;
      twist.angular.z = out.command.angular;
      if (out.request_replan)
        NODELET_INFO("path blocked at (%.2f, %.2f): stopped, waiting for the planner's next plan",
                     pose->position.x(), pose->position.y());
      if (out.state != state_) publishState(out.state);
      if (out.state == AvoidanceState::idle)
        NODELET_WARN_THROTTLE(10.0, "no path yet; holding still");
    }
    cmd_pub_.publish(twist);
  }

  void publishState(AvoidanceState s) {
    if (s == AvoidanceState::failed)
      NODELET_WARN("no new plan within ~replan_timeout while blocked: giving up until a new path arrives");
    if (s != state_) NODELET_INFO("state %s -> %s", toString(state_).c_str(), toString(s).c_str());
    state_ = s;
    std_msgs::String msg;
    msg.data = toString(s);
    state_pub_.publish(msg);
  }

  std::string world_frame_, robot_frame_;
  std::unique_ptr<AvoidanceSupervisor> supervisor_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher cmd_pub_, state_pub_;
  ros::Subscriber path_sub_, points_sub_;
  ros::Timer timer_;
  std::mutex mutex_;
  AvoidanceState state_ = AvoidanceState::idle;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::AvoidanceNodelet, nodelet::Nodelet)
