#include "depth_polygon_nav/ros/grid_conversions.hpp"

#include <cmath>

namespace depth_polygon_nav::ros_conv {

PlanarScan fromMsg(const sensor_msgs::LaserScan& msg) {
  PlanarScan s;
  s.angle_min = msg.angle_min;
  s.angle_increment = msg.angle_increment;
  s.range_min = msg.range_min;
  s.range_max = msg.range_max;
  s.ranges = msg.ranges;
  return s;
}

sensor_msgs::LaserScan toMsg(const PlanarScan& scan, const std_msgs::Header& header, double scan_time) {
  sensor_msgs::LaserScan m;
  m.header = header;
  m.angle_min = static_cast<float>(scan.angle_min);
  m.angle_increment = static_cast<float>(scan.angle_increment);
  m.angle_max = static_cast<float>(scan.ranges.empty() ? scan.angle_min : scan.angle(scan.ranges.size() - 1));
  m.range_min = static_cast<float>(scan.range_min);
  m.range_max = static_cast<float>(scan.range_max);
  m.scan_time = static_cast<float>(scan_time);
  m.time_increment = 0.0f;  // every virtual beam is cast at the same instant
  m.ranges = scan.ranges;
  return m;
}

ScanPose toScanPose(const Eigen::Isometry3d& world_T_sensor) {
  ScanPose p;
  p.origin = world_T_sensor.translation().head<2>();
  const Eigen::Vector3d x = world_T_sensor.linear().col(0);
  p.yaw = std::atan2(x.y(), x.x());
  p.upside_down = world_T_sensor.linear()(2, 2) < 0.0;
  return p;
}

void toMsg(const GridWindow& window, const std::vector<int8_t>& states, const std_msgs::Header& header,
           nav_msgs::OccupancyGrid& out) {
  out.header = header;
  out.info.map_load_time = header.stamp;
  out.info.resolution = static_cast<float>(window.resolution);
  out.info.width = static_cast<uint32_t>(window.width);
  out.info.height = static_cast<uint32_t>(window.height);
  const Point2 o = window.originPoint();
  out.info.origin.position.x = o.x();
  out.info.origin.position.y = o.y();
  out.info.origin.position.z = 0.0;
  out.info.origin.orientation.w = 1.0;
  out.info.origin.orientation.x = out.info.origin.orientation.y = out.info.origin.orientation.z = 0.0;
  out.data.assign(states.begin(), states.end());
}

}  // namespace depth_polygon_nav::ros_conv
