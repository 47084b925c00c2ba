// depth_polygon_nav/ViewFootprintStamped <-> core ViewFootprint.
#pragma once

#include <std_msgs/Header.h>

#include "depth_polygon_nav/ViewFootprintStamped.h"
#include "depth_polygon_nav/core/depth_projection.hpp"

namespace depth_polygon_nav::ros_conv {

ViewFootprintStamped toMsg(const ViewFootprint& footprint, const std_msgs::Header& header);

/// Throws std::invalid_argument naming the problem when the arrays differ in length, a value is not finite
/// or the bearings do not increase.
ViewFootprint fromMsg(const ViewFootprintStamped& msg);

}  // namespace depth_polygon_nav::ros_conv
