// Reads RobotGeometry from private parameters (~base_height, ~ptu_offset [x,y,z], ~camera_offset [x,y,z],
// ~epsilon rad, ~tilt_offset rad); missing ones keep the thesis robot's values, a present one that is not a
// finite number (or a vector without 3) is a ParameterError naming it.
#pragma once

#include <ros/node_handle.h>

#include "depth_polygon_nav/perception/robot_geometry.hpp"

namespace depth_polygon_nav::ros_params {

RobotGeometry readRobotGeometry(const ros::NodeHandle& private_nh);

}  // namespace depth_polygon_nav::ros_params
