// Nodelet depth_polygon_nav/HeadTf: a shell over HeadTfRos (ros/head_tf_ros.hpp).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "depth_polygon_nav/ros/head_tf_ros.hpp"

namespace depth_polygon_nav {

class HeadTfNodelet : public nodelet::Nodelet {
  void onInit() override { stage_ = std::make_unique<HeadTfRos>(getNodeHandle(), getPrivateNodeHandle(), getName()); }
  std::unique_ptr<HeadTfRos> stage_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::HeadTfNodelet, nodelet::Nodelet)
