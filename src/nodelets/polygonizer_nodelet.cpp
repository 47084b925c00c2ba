// Nodelet depth_polygon_nav/Polygonizer: a shell over PolygonizerRos (ros/polygonizer_ros.hpp).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "depth_polygon_nav/ros/polygonizer_ros.hpp"

namespace depth_polygon_nav {

class PolygonizerNodelet : public nodelet::Nodelet {
  void onInit() override {
    stage_ = std::make_unique<PolygonizerRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
  }
  std::unique_ptr<PolygonizerRos> stage_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::PolygonizerNodelet, nodelet::Nodelet)
