#include "depth_polygon_nav/sim_ros/sim_messages.hpp"

#include <sensor_msgs/image_encodings.h>

#include <cstring>

namespace depth_polygon_nav::ros_conv {

geometry_msgs::TransformStamped toTransformMsg(const Eigen::Isometry3d& t, const std::string& parent,
                                               const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.transform.translation.x = t.translation().x();
  m.transform.translation.y = t.translation().y();
  m.transform.translation.z = t.translation().z();
  const Eigen::Quaterniond q(t.linear());
  m.transform.rotation.x = q.x();
  m.transform.rotation.y = q.y();
  m.transform.rotation.z = q.z();
  m.transform.rotation.w = q.w();
  return m;
}

tf2_msgs::TFMessage SimMessageFactory::pose(const sim::Simulator& sim, const ros::Time& stamp) const {
  tf2_msgs::TFMessage m;
  m.transforms.push_back(toTransformMsg(sim.mapToOdom(), frames_.map, frames_.odom, stamp));
  m.transforms.push_back(toTransformMsg(sim.odomToFootprint(), frames_.odom, frames_.base_footprint, stamp));
  return m;
}

tf2_msgs::TFMessage SimMessageFactory::staticTransforms(const sim::Simulator& sim, const ros::Time& stamp) const {
  tf2_msgs::TFMessage m;
  m.transforms.push_back(toTransformMsg(sim.baseLinkToLaser(), frames_.base_link, frames_.laser, stamp));
  return m;
}

sensor_msgs::JointState SimMessageFactory::joints(const sim::Simulator& sim, const ros::Time& stamp) const {
  sensor_msgs::JointState js;
  js.header.stamp = stamp;
  js.name = {frames_.pan_joint, frames_.tilt_joint};
  js.position = {sim.ptu().pan(), sim.ptu().tilt()};
  js.velocity = {sim.ptu().panVelocity(), sim.ptu().tiltVelocity()};
  return js;
}

sensor_msgs::LaserScan SimMessageFactory::scan(sim::Simulator& sim, const ros::Time& stamp, double scan_period) const {
  const sim::LaserParams& p = sim.config().laser;
  sensor_msgs::LaserScan s;
  s.header.stamp = stamp;
  s.header.frame_id = frames_.laser;
  s.angle_min = static_cast<float>(p.angle_min);
  s.angle_increment = static_cast<float>(p.angle_increment);
  s.angle_max = static_cast<float>(p.angle_min + (p.beams() - 1) * p.angle_increment);
  s.scan_time = static_cast<float>(scan_period);
  s.time_increment = 0.0f;  // all beams at the stamp: the simulated scan is instantaneous
  s.range_min = static_cast<float>(p.range_min);
  s.range_max = static_cast<float>(p.range_max);
  s.ranges = sim.scan();
  return s;
}

void SimMessageFactory::depth(sim::Simulator& sim, const ros::Time& stamp, sensor_msgs::Image& image,
                              sensor_msgs::CameraInfo& info) {
  const CameraModel& c = sim.config().camera;
  sim.renderDepth(mm_);
  image.header.stamp = stamp;
  image.header.frame_id = frames_.optical;
  image.width = static_cast<uint32_t>(c.width);
  image.height = static_cast<uint32_t>(c.height);
  image.encoding = sensor_msgs::image_encodings::TYPE_16UC1;
  image.is_bigendian = 0;
  image.step = image.width * 2;
  image.data.resize(mm_.size() * 2);
  std::memcpy(image.data.data(), mm_.data(), image.data.size());  // little-endian host, as is_bigendian says
  info = toCameraInfo(c, frames_.optical, stamp);
}

}  // namespace depth_polygon_nav::ros_conv
