#include "depth_polygon_nav/ros/robot_position.hpp"

#include <ros/console.h>
#include <tf2/exceptions.h>

namespace depth_polygon_nav {

Point2 RobotPosition::at(const ros::Time& stamp, bool* known) {
  std::string error;
  // canTransform without a timeout answers from the buffer as it is; lookupTransform then cannot wait either.
  if (tf_.canTransform(fixed_frame_, robot_frame_, stamp, &error)) {
    try {
      const auto t = tf_.lookupTransform(fixed_frame_, robot_frame_, stamp);
      last_ = Point2(t.transform.translation.x, t.transform.translation.y);
      if (known) *known = true;
      return last_;
    } catch (const tf2::TransformException& e) {  // the buffer was cleared in between (time jumped back)
      error = e.what();
    }
  }
  ROS_WARN_THROTTLE(5.0, "no transform %s -> %s at %.3f (%s); keeping the last robot position (%.2f, %.2f)",
                    fixed_frame_.c_str(), robot_frame_.c_str(), stamp.toSec(), error.c_str(), last_.x(), last_.y());
  if (known) *known = false;
  return last_;
}

}  // namespace depth_polygon_nav
