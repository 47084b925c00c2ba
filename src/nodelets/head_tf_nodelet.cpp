// Nodelet depth_polygon_nav/HeadTf: broadcasts the sensor head of the thesis robot (ch. 5.3) on tf.
// Static: base_footprint -> base_link -> ptu_base, ptu_link -> camera_link -> optical frame.
// Dynamic: ptu_base -> ptu_link from the pan/tilt joint states, stamped with the joint state's time.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "depth_polygon_nav/ros/head_transforms.hpp"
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
    ros_conv::HeadFrames& f = frames_;
    pnh.param("footprint_frame", f.footprint, f.footprint);
    pnh.param("base_frame", f.base, f.base);
    pnh.param("ptu_base_frame", f.ptu_base, f.ptu_base);
    pnh.param("ptu_frame", f.ptu, f.ptu);
    pnh.param("camera_frame", f.camera, f.camera);
    pnh.param("optical_frame", f.optical, f.optical);
    pnh.param("pan_joint", f.pan_joint, f.pan_joint);
    pnh.param("tilt_joint", f.tilt_joint, f.tilt_joint);
    static_broadcaster_.sendTransform(ros_conv::headStaticTransforms(geometry_, frames_, ros::Time::now()));
    joints_sub_ = getNodeHandle().subscribe("joint_states", 20, &HeadTfNodelet::onJoints, this);
  }

  void onJoints(const sensor_msgs::JointState::ConstPtr& msg) {
    try {
      const auto joints = ros_conv::readPanTilt(*msg, frames_, joints_);
      if (!joints) return;  // another mechanism's joints on the same topic
      joints_ = *joints;
    } catch (const std::invalid_argument& e) {
      NODELET_ERROR_THROTTLE(5.0, "HeadTf: %s, ignored", e.what());
      return;
    }
    const ros::Time stamp = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
    broadcaster_.sendTransform(ros_conv::headJointTransform(geometry_, frames_, joints_, stamp));
  }

  RobotGeometry geometry_;
  ros_conv::HeadFrames frames_;
  ros_conv::PanTilt joints_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  tf2_ros::TransformBroadcaster broadcaster_;
  ros::Subscriber joints_sub_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::HeadTfNodelet, nodelet::Nodelet)
