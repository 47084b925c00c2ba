// Nodelet depth_polygon_nav/DepthToPoints: a shell over DepthToPointsRos (ros/depth_to_points_ros.hpp).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "depth_polygon_nav/ros/depth_to_points_ros.hpp"

namespace depth_polygon_nav {

class DepthToPointsNodelet : public nodelet::Nodelet {
  void onInit() override {
    stage_ = std::make_unique<DepthToPointsRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
  }
  std::unique_ptr<DepthToPointsRos> stage_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::DepthToPointsNodelet, nodelet::Nodelet)
