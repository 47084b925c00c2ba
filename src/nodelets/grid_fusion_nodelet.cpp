// Nodelet depth_polygon_nav/GridFusion: a shell over GridFusionRos (ros/grid_fusion_ros.hpp).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "depth_polygon_nav/ros/grid_fusion_ros.hpp"

namespace depth_polygon_nav {

class GridFusionNodelet : public nodelet::Nodelet {
  void onInit() override {
    stage_ = std::make_unique<GridFusionRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
  }
  std::unique_ptr<GridFusionRos> stage_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::GridFusionNodelet, nodelet::Nodelet)
