// Nodelet depth_polygon_nav/WorldModel: a shell over WorldModelRos (ros/world_model_ros.hpp).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "depth_polygon_nav/ros/world_model_ros.hpp"

namespace depth_polygon_nav {

class WorldModelNodelet : public nodelet::Nodelet {
  void onInit() override {
    stage_ = std::make_unique<WorldModelRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
  }
  std::unique_ptr<WorldModelRos> stage_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::WorldModelNodelet, nodelet::Nodelet)
