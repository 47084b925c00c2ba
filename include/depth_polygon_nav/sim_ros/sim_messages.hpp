// Messages of the simulated robot, shared by `dpn simulate` (rosbag) and the live scene_simulator node, so
// a bag and a live run carry the same topics, frames and encodings.
//
// Topics: /tf (map -> odom, the localization's correction, and odom -> base_footprint, the drifting
// odometry; REP-105), /tf_static (base_link -> laser),
// /joint_states (ptu_pan, ptu_tilt: reported angles, tilt without the offset), /camera/depth/image_raw
// (16UC1 mm) + /camera/depth/camera_info, /scan. The head frames (base_footprint -> ... -> optical) are
// NOT produced here: the head tf broadcaster derives them from /joint_states.
#pragma once

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <Eigen/Geometry>
#include <string>

#include "depth_polygon_nav/ros/conversions.hpp"
#include "depth_polygon_nav/sim/simulator.hpp"

namespace depth_polygon_nav::ros_conv {

struct SimFrames {
  std::string map = "map";  ///< the scene's frame
  std::string odom = "odom";
  std::string base_footprint = "base_footprint";
  std::string base_link = "base_link";
  std::string laser = "laser";
  std::string optical = "camera_depth_optical_frame";
  std::string pan_joint = "ptu_pan";
  std::string tilt_joint = "ptu_tilt";
};

struct SimTopics {
  static constexpr const char* kTf = "/tf";
  static constexpr const char* kTfStatic = "/tf_static";
  static constexpr const char* kJointStates = "/joint_states";
  static constexpr const char* kDepth = "/camera/depth/image_raw";
  static constexpr const char* kCameraInfo = "/camera/depth/camera_info";
  static constexpr const char* kScan = "/scan";
};

geometry_msgs::TransformStamped toTransformMsg(const Eigen::Isometry3d& t, const std::string& parent,
                                               const std::string& child, const ros::Time& stamp);

/// Builds each stream's message from the simulator's current state; stamps are the caller's.
class SimMessageFactory {
 public:
  explicit SimMessageFactory(SimFrames frames = {}) : frames_(std::move(frames)) {}

  tf2_msgs::TFMessage pose(const sim::Simulator& sim, const ros::Time& stamp) const;
  tf2_msgs::TFMessage staticTransforms(const sim::Simulator& sim, const ros::Time& stamp) const;
  sensor_msgs::JointState joints(const sim::Simulator& sim, const ros::Time& stamp) const;
  /// Renders (draws noise): call once per published frame.
  sensor_msgs::LaserScan scan(sim::Simulator& sim, const ros::Time& stamp, double scan_period) const;
  void depth(sim::Simulator& sim, const ros::Time& stamp, sensor_msgs::Image& image, sensor_msgs::CameraInfo& info);

  const SimFrames& frames() const { return frames_; }

 private:
  SimFrames frames_;
  std::vector<uint16_t> mm_;
};

}  // namespace depth_polygon_nav::ros_conv
