#include "depth_polygon_nav/ros/footprint_conversions.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace depth_polygon_nav::ros_conv {

ViewFootprintStamped toMsg(const ViewFootprint& footprint, const std_msgs::Header& header) {
  ViewFootprintStamped msg;
  msg.header = header;
  msg.apex.x = footprint.apex.x();
  msg.apex.y = footprint.apex.y();
  msg.centre_bearing = footprint.centre_bearing;
  msg.bearings = footprint.bearings;
  msg.near = footprint.near;
  msg.far = footprint.far;
  return msg;
}

namespace {
void requireFinite(const std::vector<double>& v, const char* name) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument("view footprint: " + std::string(name) + "[" + std::to_string(i) +
                                  "] is not finite");
}
}  // namespace

ViewFootprint fromMsg(const ViewFootprintStamped& msg) {
  if (msg.near.size() != msg.bearings.size() || msg.far.size() != msg.bearings.size())
    throw std::invalid_argument("view footprint: bearings, near and far differ in length (" +
                                std::to_string(msg.bearings.size()) + ", " + std::to_string(msg.near.size()) +
                                ", " + std::to_string(msg.far.size()) + ")");
  if (!std::isfinite(msg.apex.x) || !std::isfinite(msg.apex.y) || !std::isfinite(msg.centre_bearing))
    throw std::invalid_argument("view footprint: apex or centre_bearing is not finite");
  requireFinite(msg.bearings, "bearings");
  requireFinite(msg.near, "near");
  requireFinite(msg.far, "far");
  for (size_t i = 1; i < msg.bearings.size(); ++i)
    if (!(msg.bearings[i] > msg.bearings[i - 1]))
      throw std::invalid_argument("view footprint: bearings do not increase at index " + std::to_string(i));
  ViewFootprint f;
  f.apex = Point2(msg.apex.x, msg.apex.y);
  f.centre_bearing = msg.centre_bearing;
  f.bearings = msg.bearings;
  f.near = msg.near;
  f.far = msg.far;
  return f;
}

}  // namespace depth_polygon_nav::ros_conv
