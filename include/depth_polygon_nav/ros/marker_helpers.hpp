// Small pieces every rviz marker publisher of the package needs.
#pragma once

#include <std_msgs/Header.h>
#include <visualization_msgs/Marker.h>

#include <string>

namespace depth_polygon_nav::ros_conv {

/// An ADD marker with an identity pose; scale and colour are the caller's.
inline visualization_msgs::Marker makeMarker(const std_msgs::Header& header, const std::string& ns, int id, int type) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  return m;
}

}  // namespace depth_polygon_nav::ros_conv
