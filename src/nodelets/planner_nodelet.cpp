// Nodelet depth_polygon_nav/Planner: a shell over PlannerRos (ros/planner_ros.hpp).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "depth_polygon_nav/ros/planner_ros.hpp"

namespace depth_polygon_nav {

class PlannerNodelet : public nodelet::Nodelet {
  void onInit() override { stage_ = std::make_unique<PlannerRos>(getNodeHandle(), getPrivateNodeHandle(), getName()); }
  std::unique_ptr<PlannerRos> stage_;
};

}  // namespace depth_polygon_nav

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::PlannerNodelet, nodelet::Nodelet)
