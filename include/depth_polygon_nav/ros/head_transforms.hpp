// The sensor head's transforms as tf messages: what the HeadTf nodelet broadcasts, and what offline tools
// feed a tf2::BufferCore when they replay a bag without it.
#pragma once

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/JointState.h>

#include <optional>
#include <string>
#include <vector>

#include "depth_polygon_nav/perception/robot_geometry.hpp"

namespace depth_polygon_nav::ros_conv {

/// The links of urdf/thesis_robot.urdf, so HeadTf and robot_state_publisher give the same tree; the sensor
/// frames are rgbd_launch's (camera_link -> camera_depth_frame -> camera_depth_optical_frame).
struct HeadFrames {
  std::string footprint = "base_footprint", base = "base_link", ptu_base = "ptu_base", pan = "ptu_pan_link",
              tilt = "ptu_tilt_link", ptu = "ptu_link", camera = "camera_link", depth = "camera_depth_frame",
              optical = "camera_depth_optical_frame";
  std::string pan_joint = "ptu_pan", tilt_joint = "ptu_tilt";
};

geometry_msgs::TransformStamped stampedTransform(const Eigen::Isometry3d& t, const std::string& parent,
                                                 const std::string& child, const ros::Time& stamp);

/// The fixed parts: footprint -> base -> ptu_base, tilt -> ptu (the tilt offset), ptu -> camera -> depth
/// (identity) -> optical.
std::vector<geometry_msgs::TransformStamped> headStaticTransforms(const RobotGeometry& geometry,
                                                                  const HeadFrames& frames, const ros::Time& stamp);

struct PanTilt {
  double pan = 0.0, tilt = 0.0;  ///< rad, as reported (REP-103 signs, tilt without the offset)
};

/// The pan/tilt readings of a joint state; a joint the message does not carry keeps its `last` value.
/// nullopt when the message carries neither joint (another mechanism's joints on the same topic).
/// Throws InputError for a non-finite reading.
std::optional<PanTilt> readPanTilt(const sensor_msgs::JointState& msg, const HeadFrames& frames, PanTilt last);

/// The joints for the readings, stamped `stamp`: ptu_base -> ptu_pan_link, ptu_pan_link -> ptu_tilt_link.
/// (The tilt offset is a fixed part: the joints need no geometry.)
std::vector<geometry_msgs::TransformStamped> headJointTransforms(const HeadFrames& frames, const PanTilt& joints,
                                                                 const ros::Time& stamp);

}  // namespace depth_polygon_nav::ros_conv
