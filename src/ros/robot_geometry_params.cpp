#include "depth_polygon_nav/ros/robot_geometry_params.hpp"
#include "depth_polygon_nav/common/errors.hpp"

#include <XmlRpcValue.h>

#include <cmath>
#include <vector>

namespace depth_polygon_nav::ros_params {

namespace {
// A present parameter that is not a finite number is an error naming it; only a missing one keeps the default.
double toNumber(XmlRpc::XmlRpcValue v, const std::string& key) {  // a copy: XmlRpcValue reads are non-const
  double x = 0.0;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble)
    x = static_cast<double>(v);
  else if (v.getType() == XmlRpc::XmlRpcValue::TypeInt)
    x = static_cast<int>(v);
  else
    throw ParameterError("~" + key + " must be a number");
  if (!std::isfinite(x)) throw ParameterError("~" + key + " must be finite");
  return x;
}

void readNumber(const ros::NodeHandle& nh, const std::string& key, double& out) {
  XmlRpc::XmlRpcValue v;
  if (nh.getParam(key, v)) out = toNumber(v, key);
}

void readVector(const ros::NodeHandle& nh, const std::string& key, Eigen::Vector3d& out) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(key, v)) return;
  if (v.getType() != XmlRpc::XmlRpcValue::TypeArray || v.size() != 3)
    throw ParameterError("~" + key + " needs 3 numbers [x, y, z]");
  for (int i = 0; i < 3; ++i) out[i] = toNumber(v[i], key);
}
}  // namespace

RobotGeometry readRobotGeometry(const ros::NodeHandle& nh) {
  RobotGeometry g;
  readNumber(nh, "base_height", g.base_height);
  readVector(nh, "ptu_offset", g.ptu_offset);
  readVector(nh, "camera_offset", g.camera_offset);
  readNumber(nh, "epsilon", g.epsilon);
  readNumber(nh, "tilt_offset", g.tilt_offset);
  g.validate();
  return g;
}

}  // namespace depth_polygon_nav::ros_params
