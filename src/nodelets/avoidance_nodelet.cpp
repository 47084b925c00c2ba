// Nodelet depth_polygon_nav/Avoidance: a shell over AvoidanceRos (ros/avoidance_ros.hpp).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "depth_polygon_nav/ros/avoidance_ros.hpp"

namespace depth_polygon_nav {

class AvoidanceNodelet : public nodelet::Nodelet {
  void onInit() override {
    stage_ = std::make_unique<AvoidanceRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
  }
  std::unique_ptr<AvoidanceRos> stage_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::AvoidanceNodelet, nodelet::Nodelet)
