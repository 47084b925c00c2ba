#include "depth_polygon_nav/ros/head_tf_ros.hpp"

#include <chrono>

#include "depth_polygon_nav/ros/robot_geometry_params.hpp"

namespace depth_polygon_nav {

HeadTfRos::HeadTfRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name), diagnostics_(nh, pnh, name, pnh.param("expected_rate", 0.0)) {
  diagnostics_.setState([this](diagnostic_updater::DiagnosticStatusWrapper& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    status.add("joint states of other joints", other_joints_);
    status.add("pan (rad)", joints_.pan);
    status.add("tilt (rad)", joints_.tilt);
  });
  try {
    geometry_ = ros_params::readRobotGeometry(pnh_);  // throws ParameterError naming the parameter
  } catch (const std::exception& e) {
    ROS_ERROR("%s: bad robot geometry parameter (%s); broadcasting nothing until it is fixed", name_.c_str(), e.what());
    diagnostics_.setConfigError(e.what());
    diagnostics_.publishNow();
    return;
  }
  ros_conv::HeadFrames& f = frames_;
  pnh_.param("footprint_frame", f.footprint, f.footprint);
  pnh_.param("base_frame", f.base, f.base);
  pnh_.param("ptu_base_frame", f.ptu_base, f.ptu_base);
  pnh_.param("pan_frame", f.pan, f.pan);
  pnh_.param("tilt_frame", f.tilt, f.tilt);
  pnh_.param("ptu_frame", f.ptu, f.ptu);
  pnh_.param("camera_frame", f.camera, f.camera);
  pnh_.param("depth_frame", f.depth, f.depth);
  pnh_.param("optical_frame", f.optical, f.optical);
  pnh_.param("pan_joint", f.pan_joint, f.pan_joint);
  pnh_.param("tilt_joint", f.tilt_joint, f.tilt_joint);
  static_broadcaster_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
  broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();
  static_broadcaster_->sendTransform(ros_conv::headStaticTransforms(geometry_, frames_, ros::Time::now()));
  // tf holds static transforms at any time, but tools that show their stamps would show one from the old time.
  time_jumps_.onJump([this] {
    static_broadcaster_->sendTransform(ros_conv::headStaticTransforms(geometry_, frames_, ros::Time::now()));
  });
  running_ = true;
  joints_sub_ = nh_.subscribe("joint_states", 20, &HeadTfRos::onJoints, this);
}

void HeadTfRos::onJoints(const sensor_msgs::JointState::ConstPtr& msg) {
  const auto cpu = diagnostics_.cpuScope();
  const auto t0 = std::chrono::steady_clock::now();
  diagnostics_.received();
  if (!time_jumps_.admit(msg->header.stamp, "joint_states")) return;  // sent before ROS time jumped back
  ros_conv::PanTilt joints;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      const auto read = ros_conv::readPanTilt(*msg, frames_, joints_);
      if (!read) {
        ++other_joints_;  // another mechanism's joints on the same topic: not an error
        return;
      }
      joints_ = joints = *read;
    } catch (const std::invalid_argument& e) {
      diagnostics_.droppedBadInput(e.what());
      ROS_ERROR_THROTTLE(5.0, "%s: %s, ignored", name_.c_str(), e.what());
      return;
    }
  }
  const ros::Time stamp = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
  broadcaster_->sendTransform(ros_conv::headJointTransforms(frames_, joints, stamp));
  diagnostics_.processed(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
}

}  // namespace depth_polygon_nav
