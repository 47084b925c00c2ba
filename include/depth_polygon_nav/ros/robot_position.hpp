// The robot's position in the world frame from tf, with a defined answer when tf has none: the last
// position that was known (NaN before the first one), plus a warning throttled to one per few seconds.
// Never waits: a caller that wants to give tf time queues its message (ros/tf_wait_queue.hpp) and asks
// once tf can answer or the wait is over.
#pragma once

#include <ros/time.h>
#include <tf2_ros/buffer.h>

#include <cmath>
#include <string>

#include "depth_polygon_nav/common/geometry.hpp"

namespace depth_polygon_nav {

class RobotPosition {
 public:
  RobotPosition(const tf2_ros::Buffer& tf, std::string world_frame, std::string robot_frame)
      : tf_(tf), fixed_frame_(std::move(world_frame)), robot_frame_(std::move(robot_frame)) {}

  /// world -> robot origin at `stamp` as tf knows it now; when tf cannot answer, the last known position.
  /// `known` (optional) tells whether this answer came from tf at `stamp`.
  Point2 at(const ros::Time& stamp, bool* known = nullptr);
  /// The last known position; NaN before tf answered once.
  const Point2& last() const { return last_; }
  const std::string& robotFrame() const { return robot_frame_; }

 private:
  const tf2_ros::Buffer& tf_;
  std::string fixed_frame_, robot_frame_;
  Point2 last_{std::nan(""), std::nan("")};
};

}  // namespace depth_polygon_nav
