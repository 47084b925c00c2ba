// Nodelet depth_polygon_nav/HeadTf: broadcasts the sensor head of the thesis robot (ch. 5.3) on tf.
// Static: base_footprint -> base_link -> ptu_base, ptu_link -> camera_link -> optical frame.
// Dynamic: ptu_base -> ptu_link from the pan/tilt joint states, stamped with the joint state's time.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cmath>
#include <memory>

#include "depth_polygon_nav/ros/robot_geometry_params.hpp"

namespace depth_polygon_nav {

class HeadTfNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    try {
      geometry_ = ros_params::readRobotGeometry(pnh);
    } catch (const std::exception& e) {
      NODELET_ERROR("HeadTf: bad robot geometry parameter (%s); using the defaults", e.what());
      geometry_ = RobotGeometry();
    }
    pnh.param<std::string>("footprint_frame", footprint_frame_, "base_footprint");
    pnh.param<std::string>("base_frame", base_frame_, "base_link");
    pnh.param<std::string>("ptu_base_frame", ptu_base_frame_, "ptu_base");
    pnh.param<std::string>("ptu_frame", ptu_frame_, "ptu_link");
    pnh.param<std::string>("camera_frame", camera_frame_, "camera_link");
    pnh.param<std::string>("optical_frame", optical_frame_, "camera_depth_optical_frame");
    pnh.param<std::string>("pan_joint", pan_joint_, "ptu_pan");
    pnh.param<std::string>("tilt_joint", tilt_joint_, "ptu_tilt");

    ros::Time now = ros::Time::now();
    std::vector<geometry_msgs::TransformStamped> fixed = {
        stamped(geometry_.baseFootprintToBaseLink(), footprint_frame_, base_frame_, now),
        stamped(geometry_.baseLinkToPtuBase(), base_frame_, ptu_base_frame_, now),
        stamped(geometry_.ptuLinkToCameraLink(), ptu_frame_, camera_frame_, now),
        stamped(RobotGeometry::cameraLinkToOptical(), camera_frame_, optical_frame_, now)};
    static_broadcaster_.sendTransform(fixed);
    joints_sub_ = getNodeHandle().subscribe("joint_states", 20, &HeadTfNodelet::onJoints, this);
  }

  static geometry_msgs::TransformStamped stamped(const Eigen::Isometry3d& t, const std::string& parent,
                                                 const std::string& child, const ros::Time& stamp) {
    geometry_msgs::TransformStamped m = tf2::eigenToTransform(t);
    m.header.frame_id = parent;
    m.header.stamp = stamp;
    m.child_frame_id = child;
    return m;
  }

  void onJoints(const sensor_msgs::JointState::ConstPtr& msg) {
    int pan_i = -1, tilt_i = -1;
    for (size_t i = 0; i < msg->name.size(); ++i) {
      if (msg->name[i] == pan_joint_) pan_i = static_cast<int>(i);
      if (msg->name[i] == tilt_joint_) tilt_i = static_cast<int>(i);
    }
    if (pan_i < 0 && tilt_i < 0) return;  // another mechanism's joints on the same topic
    auto position = [&](int i, double last) {
      return i >= 0 && static_cast<size_t>(i) < msg->position.size() ? msg->position[i] : last;
    };
    const double pan = position(pan_i, pan_), tilt = position(tilt_i, tilt_);
    if (!std::isfinite(pan) || !std::isfinite(tilt)) {
      NODELET_ERROR_THROTTLE(5.0, "HeadTf: joint state with non-finite pan/tilt ignored");
      return;
    }
    pan_ = pan;
    tilt_ = tilt;
    broadcaster_.sendTransform(stamped(geometry_.ptuBaseToPtuLink(pan_, tilt_), ptu_base_frame_, ptu_frame_,
                                       msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp));
  }

  RobotGeometry geometry_;
  std::string footprint_frame_, base_frame_, ptu_base_frame_, ptu_frame_, camera_frame_, optical_frame_;
  std::string pan_joint_, tilt_joint_;
  double pan_ = 0.0, tilt_ = 0.0;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  tf2_ros::TransformBroadcaster broadcaster_;
  ros::Subscriber joints_sub_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::HeadTfNodelet, nodelet::Nodelet)
