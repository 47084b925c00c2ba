// Nodelet depth_polygon_nav/FreenectDriver: a shell over FreenectDriverRos (ros/freenect/freenect_driver_ros.hpp).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "depth_polygon_nav/ros/freenect/freenect_driver_ros.hpp"

namespace depth_polygon_nav {

class FreenectDriverNodelet : public nodelet::Nodelet {
  void onInit() override {
    stage_ = std::make_unique<FreenectDriverRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
  }
  std::unique_ptr<FreenectDriverRos> stage_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::FreenectDriverNodelet, nodelet::Nodelet)
