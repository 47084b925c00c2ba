// The ROS side of the avoidance loop (nodelet depth_polygon_nav/Avoidance, thesis 4.4.5), as a class gtest
// can construct: drives the Planner's line/arc path with the AvoidanceSupervisor, checking it against the
// obstacle points of the current depth frame; stops in front of a blockage and waits for the Planner's next
// plan, or drives the old path on once the blockage has gone.
//
// Replanning: the Planner already replans from the robot's tf pose on every new polygons message, i.e. each
// time the world model has been rebuilt from a new frame. So this class calls nothing: after a stop it waits
// for that next plan_segments message (no service round trip, no goal bookkeeping here, and nothing that
// blocks a manager thread). An empty plan (the Planner found none, e.g. a person stands in the way) is not a
// new plan: the old path is kept and driven again once it is clear for ~clear_time.
//
//   subscribes  plan_segments (LineArcPath), obstacle_points (PointCloud2, world frame), tf world -> robot
//   publishes   cmd_vel (geometry_msgs/Twist) at ~rate, ~state (std_msgs/String, latched, on change)
//   parameters  ~rate (Hz), ~fixed_frame, ~robot_frame, ~expected_rate (Hz of obstacle_points, diagnostics),
//               and SupervisorParams::from's (avoidance/avoidance_supervisor.hpp); live (cfg/Avoidance.cfg):
//               ~max_linear, ~max_angular, ~max_linear_accel, ~max_angular_accel, ~lookahead,
//               ~check_distance, ~margin, ~clear_time, ~replan_timeout
// The robot pose is the latest tf knows (canTransform without waiting); a control step without one stops
// the robot and is counted as dropped for tf. With a bad parameter nothing is advertised (no cmd_vel) and
// /diagnostics says ERROR naming it.
#pragma once

#include <ros/ros.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "depth_polygon_nav/AvoidanceConfig.h"
#include "depth_polygon_nav/LineArcPath.h"
#include "depth_polygon_nav/avoidance/avoidance_supervisor.hpp"
#include "depth_polygon_nav/ros/live_parameters.hpp"
#include "depth_polygon_nav/ros/stage_diagnostics.hpp"

namespace depth_polygon_nav {

class AvoidanceRos {
 public:
  AvoidanceRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  /// The supervisor's settings in use (after the last accepted change).
  SupervisorParams params() const;
  AvoidanceState state() const;
  const StageDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  void applyParameters(const ParameterSource& source);
  void start();  ///< subscribes and advertises, once, after the first accepted parameters
  bool inWorld(const std_msgs::Header& h, const char* what);
  void onPath(const LineArcPath::ConstPtr& msg);
  void onPoints(const sensor_msgs::PointCloud2::ConstPtr& msg);
  void onTimer(const ros::TimerEvent&);
  std::optional<PlanarPose> robotPose();
  void publishState(AvoidanceState s);

  ros::NodeHandle nh_, pnh_;
  std::string name_, fixed_frame_, robot_frame_;
  double rate_ = 10.0;
  mutable std::mutex mutex_;  // guards supervisor_, state_ and the last command
  std::unique_ptr<AvoidanceSupervisor> supervisor_;
  AvoidanceState state_ = AvoidanceState::kIdle;
  StageDiagnostics diagnostics_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Publisher cmd_pub_, state_pub_;
  ros::Subscriber path_sub_, points_sub_;
  ros::Timer timer_;
  std::unique_ptr<LiveParameters<AvoidanceConfig>> live_;
};

}  // namespace depth_polygon_nav
