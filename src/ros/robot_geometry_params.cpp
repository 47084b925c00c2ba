#include "depth_polygon_nav/ros/robot_geometry_params.hpp"
#include "depth_polygon_nav/common/errors.hpp"

#include <stdexcept>
#include <vector>

namespace depth_polygon_nav::ros_params {

namespace {
void readVector(const ros::NodeHandle& nh, const std::string& key, Eigen::Vector3d& out) {
  std::vector<double> v;
  if (!nh.getParam(key, v)) return;
  if (v.size() != 3) throw ParameterError("~" + key + " needs 3 numbers [x, y, z]");
  out = Eigen::Vector3d(v[0], v[1], v[2]);
}
}  // namespace

RobotGeometry readRobotGeometry(const ros::NodeHandle& nh) {
  RobotGeometry g;
  nh.param("base_height", g.base_height, g.base_height);
  readVector(nh, "ptu_offset", g.ptu_offset);
  readVector(nh, "camera_offset", g.camera_offset);
  nh.param("epsilon", g.epsilon, g.epsilon);
  nh.param("tilt_offset", g.tilt_offset, g.tilt_offset);
  g.validate();
  return g;
}

}  // namespace depth_polygon_nav::ros_params
