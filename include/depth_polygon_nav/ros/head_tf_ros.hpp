// The ROS side of the sensor head's tf (nodelet depth_polygon_nav/HeadTf, thesis ch. 5.3), as a class gtest
// can construct.
//   subscribes  joint_states (sensor_msgs/JointState: the pan/tilt readings)
//   broadcasts  static: footprint -> base -> ptu_base, tilt -> ptu, ptu -> camera -> depth -> optical frame;
//               dynamic: ptu_base -> pan -> tilt from each joint state, stamped with its time
//               (the frames and values of urdf/thesis_robot.urdf under robot_state_publisher)
//   parameters  robot geometry (ros/robot_geometry_params.hpp), ~*_frame names, ~pan_joint, ~tilt_joint,
//               ~expected_rate (Hz of the joint states, for diagnostics)
// A bad geometry parameter is an ERROR on /diagnostics naming it and nothing is broadcast: a head placed by
// default values would put every obstacle in the wrong place without anyone noticing.
// When ROS time jumps back (a looped bag) the static transforms go out again stamped in the new time, and joint
// states still stamped in the old one are dropped (ros/time_jump_watch.hpp).
#pragma once

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "depth_polygon_nav/perception/robot_geometry.hpp"
#include "depth_polygon_nav/ros/head_transforms.hpp"
#include "depth_polygon_nav/ros/stage_diagnostics.hpp"
#include "depth_polygon_nav/ros/time_jump_watch.hpp"

namespace depth_polygon_nav {

class HeadTfRos {
 public:
  HeadTfRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

  /// False when a parameter kept the stage from starting (see diagnostics()).
  bool running() const { return running_; }
  const StageDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  void onJoints(const sensor_msgs::JointState::ConstPtr& msg);

  ros::NodeHandle nh_, pnh_;
  std::string name_;
  RobotGeometry geometry_;
  ros_conv::HeadFrames frames_;
  bool running_ = false;
  std::mutex mutex_;  // guards joints_ and the counters
  ros_conv::PanTilt joints_;
  uint64_t other_joints_ = 0;     ///< joint states of another mechanism on the same topic
  StageDiagnostics diagnostics_;  // after what its state callback reads: its timer stops first
  TimeJumpWatch time_jumps_;
  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> static_broadcaster_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> broadcaster_;
  ros::Subscriber joints_sub_;
};

}  // namespace depth_polygon_nav
