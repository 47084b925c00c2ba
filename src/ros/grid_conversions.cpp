#include "depth_polygon_nav/ros/grid_conversions.hpp"

#include <cmath>
#include <string>

#include "depth_polygon_nav/common/errors.hpp"

namespace depth_polygon_nav::ros_conv {

namespace {
constexpr double kTwoPi = 6.283185307179586;
constexpr size_t kMaxBeams = 100000;

void requireConsistentAngles(const sensor_msgs::LaserScan& msg) {
  const double inc = msg.angle_increment, lo = msg.angle_min, hi = msg.angle_max;
  if (!(std::isfinite(lo) && std::isfinite(hi) && std::isfinite(inc) && inc != 0.0))
    throw InputError("laser scan angle_min, angle_max and angle_increment must be finite, the increment non-zero");
  if (msg.ranges.size() > kMaxBeams)
    throw InputError("laser scan has " + std::to_string(msg.ranges.size()) + " ranges, more than " +
                     std::to_string(kMaxBeams));
  if (std::abs(hi - lo) > kTwoPi + std::abs(inc))
    throw InputError("laser scan spans " + std::to_string(hi - lo) + " rad, more than a turn");
  if (msg.ranges.empty()) return;
  // Drivers disagree by one beam on whether angle_max is the last beam's angle; more is not a rounding error.
  const double last = lo + static_cast<double>(msg.ranges.size() - 1) * inc;
  if (!(std::abs(last - hi) <= 1.5 * std::abs(inc) + 1e-4))
    throw InputError("laser scan angles do not match its " + std::to_string(msg.ranges.size()) +
                     " ranges: angle_min + (n-1) * angle_increment = " + std::to_string(last) +
                     " but angle_max = " + std::to_string(hi));
}
}  // namespace

PlanarScan fromMsg(const sensor_msgs::LaserScan& msg) {
  requireConsistentAngles(msg);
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
