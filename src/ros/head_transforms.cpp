#include "depth_polygon_nav/ros/head_transforms.hpp"
#include "depth_polygon_nav/common/errors.hpp"

#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <stdexcept>

namespace depth_polygon_nav::ros_conv {

geometry_msgs::TransformStamped stampedTransform(const Eigen::Isometry3d& t, const std::string& parent,
                                                 const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped m = tf2::eigenToTransform(t);
  m.header.frame_id = parent;
  m.header.stamp = stamp;
  m.child_frame_id = child;
  return m;
}

std::vector<geometry_msgs::TransformStamped> headStaticTransforms(const RobotGeometry& g, const HeadFrames& f,
                                                                  const ros::Time& stamp) {
  return {stampedTransform(g.baseFootprintToBaseLink(), f.footprint, f.base, stamp),
          stampedTransform(g.baseLinkToPtuBase(), f.base, f.ptu_base, stamp),
          stampedTransform(g.tiltLinkToPtuLink(), f.tilt, f.ptu, stamp),
          stampedTransform(g.ptuLinkToCameraLink(), f.ptu, f.camera, stamp),
          stampedTransform(Eigen::Isometry3d::Identity(), f.camera, f.depth, stamp),
          stampedTransform(RobotGeometry::cameraLinkToOptical(), f.depth, f.optical, stamp)};
}

std::optional<PanTilt> readPanTilt(const sensor_msgs::JointState& msg, const HeadFrames& f, PanTilt last) {
  bool found = false;
  for (size_t i = 0; i < msg.name.size() && i < msg.position.size(); ++i) {
    if (msg.name[i] == f.pan_joint) {
      last.pan = msg.position[i];
      found = true;
    } else if (msg.name[i] == f.tilt_joint) {
      last.tilt = msg.position[i];
      found = true;
    }
  }
  if (!found) return std::nullopt;
  if (!std::isfinite(last.pan) || !std::isfinite(last.tilt))
    throw InputError("joint state with a non-finite pan/tilt reading");
  return last;
}

std::vector<geometry_msgs::TransformStamped> headJointTransforms(const HeadFrames& f, const PanTilt& j,
                                                                 const ros::Time& stamp) {
  return {stampedTransform(RobotGeometry::ptuBaseToPanLink(j.pan), f.ptu_base, f.pan, stamp),
          stampedTransform(RobotGeometry::panLinkToTiltLink(j.tilt), f.pan, f.tilt, stamp)};
}

}  // namespace depth_polygon_nav::ros_conv
